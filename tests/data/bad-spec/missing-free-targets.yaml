# neither free nor targets
name: bad spec
design: ../../../designs/sedan.yaml
