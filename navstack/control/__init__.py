"""Control pieces shared by every robot (the saturation function σ of chapter 5).

Each robot's controller, laws and layers live in its own package under
:mod:`navstack.robots` (``robots/unicycle/``, ``robots/quad/``).
"""

from navstack.control.saturation import sigma

__all__ = ["sigma"]
