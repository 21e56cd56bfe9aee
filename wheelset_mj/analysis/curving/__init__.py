"""Curving: the quasi-static steady state of a vehicle in a constant curve (the linear closed
form of the wheelset's equations, and the MuJoCo model's own steady state by Newton), the
curving quantities of a run (Y, Q, Y/Q, sum Y, T-gamma, angle of attack) and a rig's emulation
of a curve (``docs/CURVES.md``)."""
