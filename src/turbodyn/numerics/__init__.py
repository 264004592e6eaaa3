"""Small compiled numerical building blocks shared by `transient` and `bearings` (no physics).

`lu`: the one dense LU factorisation and solve (partial pivoting) of the package.
"""
