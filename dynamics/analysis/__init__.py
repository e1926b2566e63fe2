"""The gait analysis: the section, seeds, search, Newton, limit cycles and the gait study.

``section`` (G on its free coordinates), ``seeds`` and ``search`` (starts and strategies),
``search_settings``, ``candidates``, ``newton`` (globalised Newton), ``newton_polish`` and
``polished`` (the exact-DG polish of a converged Newton), ``finite_differences``,
``map_noise``, ``limit_cycle``, ``period_two``, ``continuation``, ``floquet``, ``friction``,
``morph`` (foot morphing), ``study_runner`` (``study_gait``), ``study_walks`` (its perturbed
walks) and ``study_artifact`` (the
``GaitStudy`` artifact of the gait stage).
"""
