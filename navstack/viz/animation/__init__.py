"""Animations of finished runs (``navstack run --animate``): frames drawn from a result and
its map, one :class:`~navstack.viz.animation.movie.Movie` per run; the output writer saves
it as a GIF (and an MP4 when ffmpeg is on the PATH)."""

from navstack.viz.animation.movie import MAX_FRAMES, Movie, frame_ticks

__all__ = ["MAX_FRAMES", "Movie", "frame_ticks"]
