# nothing but comments
# expect: the file is empty; expected a mapping with the sections vehicle, bridge and analysis
