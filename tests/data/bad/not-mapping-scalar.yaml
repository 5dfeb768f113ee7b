# a scalar at the top
# expect: got a str
vehicle bridge analysis
