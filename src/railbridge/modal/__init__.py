"""The modal layer below the solver and the features that reduce the structure.

:mod:`~railbridge.modal.basis` (the damped basis: modes widened by the bearing dampers'
static shapes; the dead load; projected damping), :mod:`~railbridge.modal.observe`
(observation rows over the reduced DOFs) and :mod:`~railbridge.modal.response` (moving
forces by influence lines and the exact first-order-hold modal integration). The design
assessment and the identification both stand on it; neither imports the other.
"""
