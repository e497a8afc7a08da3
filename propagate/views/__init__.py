"""Views of histories: rerun playback (:mod:`~propagate.views.replay`) and figures
(:mod:`~propagate.views.plots`)."""
