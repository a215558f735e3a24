# a YAML syntax error stops the load
name: x
design: [../../../designs/sedan.yaml
