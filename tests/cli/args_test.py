#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Command-line rules with their exact messages: a valued option given twice is refused
# (exit 2) instead of silently keeping the last value; an empty element of a list option
# ("--speeds 10,,20") is refused; a misspelt command gets "did you mean"; the YAML test
# suite's skip says where it looked.
# usage: args_test.py KCSTEER SOURCE_ROOT       (TAP output)
import os
import subprocess
import sys
import tempfile
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])


def kcs_command(*args):
    """The kcsteer command line, behind $KCS_WRAP when it is set."""
    return tap.kcs_command(KCS, *args)


def run(*args):
    p = subprocess.run(kcs_command(*args), cwd=ROOT, capture_output=True, text=True,
                       stdin=subprocess.DEVNULL, timeout=120)
    return p.returncode, p.stdout, p.stderr


def expect(name, args, status, stderr, stdout=""):
    """Exit status and stderr exactly; stdout exactly (empty by default)."""
    rc, out, err = run(*args)
    check(name, rc == status and err == stderr and out == stdout,
          "exit %d (want %d)\nstderr: %r\nwant:   %r\nstdout: %r" % (rc, status, err, stderr, out[:300]))


def usage(cmd, text):
    return "kcsteer %s: %s\nTry 'kcsteer %s --help'.\n" % (cmd, text, cmd)


def test_repeated_options():
    sedan = "designs/sedan.yaml"
    for cmd, args, opt in (
            ("budget", ["--ay", "0.1", "--ay", "0.2"], "--ay"),
            ("budget", ["--ay=0.1", "--ay", "0.2"], "--ay"),
            ("budget", ["--speed", "20m/s", "--speed=30m/s"], "--speed"),
            ("budget", ["--format", "json", "--format", "csv"], "--format"),
            ("trim", ["--speed", "20m/s", "--speed", "30m/s", "--ay", "0.3"], "--speed"),
            ("dynamics", ["--speeds", "10m/s", "--speeds", "20m/s"], "--speeds"),
            ("sweep", ["--test", "constant-radius", "--test", "constant-speed"], "--test"),
            ("oncentre", ["--speed", "100km/h", "--speed", "80km/h"], "--speed"),
            ("sensitivity", ["--swing", "10", "--swing", "20"], "--swing"),
            ("steering", ["--ay-max", "0.5", "--ay-max", "0.6"], "--ay-max")):
        expect("%s %s twice: exit 2, exact message" % (cmd, " ".join(args)), [cmd, sedan] + args, 2,
               usage(cmd, "option '%s' given more than once" % opt))
    # -o and --output are one option: the second one must not silently win.
    with tempfile.TemporaryDirectory(prefix="kcs-args-") as tmp:
        a, b = os.path.join(tmp, "a.json"), os.path.join(tmp, "b.json")
        expect("-o then --output: refused", ["budget", sedan, "-o", a, "--output", b], 2,
               usage("budget", "option '--output' given more than once"))
        check("-o then --output: nothing written", os.listdir(tmp) == [], os.listdir(tmp))
    expect("check-spec --format twice", ["check-spec", "specs/sedan-targets.yaml", "--format", "json",
                                         "--format", "text"], 2,
           usage("check-spec", "option '--format' given more than once"))
    expect("explore --samples twice", ["explore", "specs/sedan-tolerance.yaml", "--samples", "8",
                                       "--samples", "16"], 2,
           usage("explore", "option '--samples' given more than once"))
    # Options that collect a list may repeat: two --metric give two metrics.
    rc, out, err = run("sensitivity", sedan, "--metric", "K_deg_per_g", "--metric",
                       "characteristic_speed_mps", "--format", "json")
    check("sensitivity --metric twice is still allowed", rc == 0 and "characteristic_speed_mps" in out
          and "K_deg_per_g" in out, err)


def test_list_elements():
    for arg, k in (("10,,20m/s", 2), ("10m/s,20m/s,", 3), (",10m/s", 1), ("10m/s,,", 2)):
        expect("--speeds %r: empty value %d refused" % (arg, k),
               ["dynamics", "designs/sedan.yaml", "--speeds", arg], 2,
               "kcsteer: --speeds: value %d of '%s' is empty\n" % (k, arg))
    expect("response --frequencies '1,,2' refused", ["response", "designs/sedan.yaml", "--speed", "20m/s",
                                                     "--frequencies", "1,,2"], 2,
           "kcsteer: --frequencies: value 2 of '1,,2' is empty\n")
    rc, out, err = run("dynamics", "designs/buick-1949.yaml", "--speeds", "10,20m/s", "--format", "json")
    check("--speeds 10,20 still accepted", rc == 0 and out.count('"speed_mps"') == 2, err)


def test_bare_speed():
    """A speed without a unit is refused (km/h or m/s?), with the two readings as the hint;
    a bare 0 is the same in every unit; one unit at the end of a list serves the list."""
    sedan = "designs/sedan.yaml"
    hint = "kcsteer: %s: a speed needs a unit: write %s km/h or %s m/s\n"
    expect("budget --speed 120 refused", ["budget", sedan, "--speed", "120"], 2,
           hint % ("--speed", "120", "33.3"))
    expect("oncentre --speed 30 refused", ["oncentre", sedan, "--speed", "30"], 2,
           hint % ("--speed", "30", "8.33"))
    expect("dynamics --speeds 20,30 refused", ["dynamics", sedan, "--speeds", "20,30"], 2,
           hint % ("--speeds", "20", "5.56"))
    expect("dynamics --speeds 20,30m/s,40: no unit at the end, 20 refused",
           ["dynamics", sedan, "--speeds", "20,30m/s,40"], 2, hint % ("--speeds", "20", "5.56"))
    rc, out, err = run("dynamics", sedan, "--speeds", "72,108 km/h", "--format", "json")
    # 72 km/h = 20 m/s, 108 km/h = 30 m/s.
    check("--speeds '72,108 km/h': the unit serves the list",
          rc == 0 and '"speed_mps": 20,' in out and '"speed_mps": 30,' in out, err + out[:400])
    rc, out, err = run("budget", sedan, "--speed", "0")
    check("budget --speed 0 (bare 0, parking) accepted", rc == 0, err)


def test_did_you_mean():
    for typo, cmd in (("budgt", "budget"), ("buget", "budget"), ("chek", "check"),
                      ("optimize", "optimise"), ("sweeep", "sweep"), ("explor", "explore")):
        expect("'kcsteer %s' suggests '%s'" % (typo, cmd), [typo, "designs/sedan.yaml"], 2,
               "kcsteer: unknown command '%s'; did you mean '%s'?\nTry 'kcsteer --help'.\n"
               % (typo, cmd))
    rc, out, err = run("frobnicate", "designs/sedan.yaml")
    check("a word far from every command: no suggestion, the usage",
          rc == 2 and err.startswith("kcsteer: unknown command 'frobnicate'\n\nusage: kcsteer")
          and "did you mean" not in err, err)


def test_yaml_suite_skip():
    script = os.path.join(ROOT, "tests", "cli", "yaml_suite.py")
    missing = os.path.join(tempfile.gettempdir(), "kcs-no-such-yaml-test-suite")
    env = dict(os.environ, KCS_YAML_TEST_SUITE=missing)
    p = subprocess.run([sys.executable, script, KCS, os.path.join(ROOT, "nowhere")], env=env,
                       capture_output=True, text=True, timeout=60)
    want = ("1..0 # SKIP yaml-test-suite not found at %s (set KCS_YAML_TEST_SUITE to a checkout "
            "of https://github.com/yaml/yaml-test-suite, data branch)\n" % missing)
    check("yaml-suite: $KCS_YAML_TEST_SUITE is used and the skip says where it looked",
          p.stdout == want, p.stdout + p.stderr)
    env = dict(os.environ, KCS_YAML_TEST_SUITE="no/such/dir", KCS_SOURCE_ROOT=ROOT)
    p = subprocess.run([sys.executable, script, KCS, "/nowhere"], env=env, capture_output=True,
                       text=True, timeout=60)
    check("yaml-suite: a relative $KCS_YAML_TEST_SUITE is taken from the source root",
          ("not found at %s/no/such/dir " % ROOT) in p.stdout, p.stdout)


def test_option_tables():
    """The getopt_long tables keep kcsteer's rules: whole names only, -o and -h alone,
    one message per mistake."""
    sedan = "designs/sedan.yaml"
    # getopt_long alone would take an unambiguous prefix ("--spe" for --speed).
    expect("response --spe: a prefix is not the option", ["response", sedan, "--spe", "20"], 2,
           usage("response", "unknown option '--spe'"))
    expect("check --strict=1: a flag takes no value", ["check", sedan, "--strict=1"], 2,
           usage("check", "unknown option '--strict=1'"))
    expect("budget -ojson.txt: no value glued to -o", ["budget", sedan, "-ojson.txt"], 2,
           usage("budget", "unknown option '-ojson.txt'"))
    expect("roll --: not an end-of-options marker", ["roll", sedan, "--"], 2,
           usage("roll", "unknown option '--'"))
    expect("trim --radius at the end: needs a value", ["trim", sedan, "--speed", "20m/s", "--radius"], 2,
           usage("trim", "option '--radius' needs a value"))
    # One message for a missing value (schema printed a second, "unknown format ''").
    expect("schema --format without a value: one message", ["schema", "--format"], 2,
           usage("schema", "option '--format' needs a value"))
    with tempfile.TemporaryDirectory(prefix="kcs-args-") as tmp:
        out = os.path.join(tmp, "b.json")
        rc, _, err = run("budget", sedan, "--format=json", "-o=" + out)
        check("budget -o=FILE --format=json: written there", rc == 0 and os.path.exists(out)
              and open(out).read().lstrip().startswith("{"), err)


def main():
    test_option_tables()
    test_repeated_options()
    test_list_elements()
    test_bare_speed()
    test_did_you_mean()
    test_yaml_suite_skip()
    tap.emit()
    return 0


if __name__ == "__main__":
    sys.exit(main())
