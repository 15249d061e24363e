"""The plants of the course as named python-control models.

Each function builds its matrices explicitly from the physical parameters, so the
state ordering is the one written in the docstring on every machine (a
``tf2ss`` realization would depend on whether slycot is installed). States,
inputs and outputs carry names, so models can be connected with
:func:`control.interconnect` by signal name.

The nonlinear plants (the pendulum, the valve-controlled cylinder with its
orifice equations) are :func:`control.nlsys` systems with named signals too:
linearize them with :func:`control.linearize`, simulate them with
:func:`course_lib.sim.simulate_nonlinear`.

Units are SI throughout: metres, seconds, kilograms, newtons, radians, volts,
amperes, pascals.

Modules, by the kind of plant:

- :mod:`.process` — the bath and the car of lecture i
- :mod:`.electromechanical` — the DC motor
- :mod:`.joints` — flexible, compliant and elastic joints (two inertias and a spring)
- :mod:`.pendulum` — the gravity pendulum (nonlinear)
- :mod:`.hydraulics` — the valve-controlled cylinder, linear and nonlinear
- :mod:`.robots` — the rigid joint under gravity, a two-link planar arm, a contact environment
"""

from .. import _threads  # noqa: F401  (one BLAS thread: see course_lib._threads)
from .electromechanical import dc_motor
from .hydraulics import hydraulic_cylinder, hydraulic_cylinder_nonlinear
from .joints import (compliant_joint, elastic_joint, elastic_joint_gravity, flexible_joint, flexible_joint_velocity,
                     rigid_joint_velocity)
from .pendulum import pendulum
from .process import bath_tank, cruise_car
from .robots import TwoLinkArm, Wall, contact_mass, rigid_joint, two_link_arm, wall

__all__ = [
    "bath_tank",
    "cruise_car",
    "dc_motor",
    "flexible_joint",
    "elastic_joint",
    "elastic_joint_gravity",
    "pendulum",
    "compliant_joint",
    "hydraulic_cylinder",
    "hydraulic_cylinder_nonlinear",
    "rigid_joint_velocity",
    "flexible_joint_velocity",
    "rigid_joint",
    "two_link_arm",
    "TwoLinkArm",
    "wall",
    "Wall",
    "contact_mass",
]
