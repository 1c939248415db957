"""The bearing-model studies of the seed's §2–3, each run by a ``railbridge bearing`` command.

* :mod:`~railbridge.bearing.studies.loop` — hysteresis loops of each law (seed Figs 2, 3, 6);
* :mod:`~railbridge.bearing.studies.impact` — impact test of a mass on a damaged bearing
  (seed §2.3, Figs 4–5);
* :mod:`~railbridge.bearing.studies.compare` — beam on two bearings, proposed vs linear law
  (seed §3, Figs 7–10);
* :mod:`~railbridge.bearing.studies.report` — their summary tables.

Nothing is re-exported here: each command imports only the study it runs.
"""
