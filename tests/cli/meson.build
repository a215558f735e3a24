# CLI-level tests (diagnostics, yaml-test-suite, golden) are registered here.
