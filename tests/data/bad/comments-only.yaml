# Rule: a file with nothing but comments is an empty design
# nothing here
