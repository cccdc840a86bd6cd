"""Face-gear geometry and tooth contact analysis (Sect. 2.2-2.3 of the paper, after Litvin).

design    design data -> FaceGearDesign (checked against the undercut and pointing limits)
surfaces  sympy: the shaper, pinion and generated face-gear surfaces, the equation of meshing
radial_limits  the inner radius below which the face gear is undercut, the outer one where it is pointed
tca       tooth contact analysis over a meshing cycle -> contact path, transmission error, r_m
arm       the series of eq 36 fitted to r_m -> the dynamic model's arm input
modification_fit  the profile modification fitted to the paper's range of the arm (`tca --calibrate`)
"""
