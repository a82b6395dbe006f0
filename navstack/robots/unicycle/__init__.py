"""The kinematic unicycle of thesis chapters 2-3: model (2.1), shared controller (2.2)-(2.28),
safety guard, avoidance layers, faults, run spec, assumptions, result and figures."""
