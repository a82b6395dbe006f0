"""The quad-rotor of thesis chapters 4-6: translational model (4.1), rigid body (4.7)-(4.13)
with its inner loop, the chapter-5 shared controller, layers, faults, run spec, assumptions,
result and figures."""
