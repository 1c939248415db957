"""Bearing damage identification from a measured train passage (issue 17, docs/identify.md).

``railbridge identify MEASUREMENT.nc`` finds the modes of the free vibration after the train
has left (:mod:`.oma`), compares them with the damped modes of every damage hypothesis, a
fine grid of rates of each case of seed Table 3 computed from one intact modal basis
(:mod:`.forward`, :mod:`.table`), and reports the posterior over case and rate
(:mod:`.inverse`) and what the channels can tell apart (:mod:`.design`).
"""
