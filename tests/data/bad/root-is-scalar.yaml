# Rule: the top level must be a mapping
1949 Buick
