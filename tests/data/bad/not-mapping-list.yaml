# a list at the top
# expect: expected a mapping with the sections vehicle, bridge and analysis (see docs/case-file.md), got a list
- vehicle
- bridge
