# The generator of tests/data/vehicle_small.toml lives in the commit that added it; the file is
# kept as data. Rigid properties: m = sum of masses, x_cg = first moment / m, I = second moment
# about the gimbal minus m x_cg^2 (dry uniform beam + liquid cylinders + lumped masses).
