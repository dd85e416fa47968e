"""Drawing one run: a summary figure (:mod:`.run_figure`) and an animation (:mod:`.animation`).

Both read only a :class:`~bendoframe.results.result.Result` (its paths and kept wall profiles), so
a result file can be drawn without the plugins that computed it. matplotlib draws (the
``plots`` extra); an MP4 needs ffmpeg from imageio-ffmpeg (the ``video`` extra).
"""
