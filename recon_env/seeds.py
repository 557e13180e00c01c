"""Which seeds may be used for what: the one place the disjoint ranges are written.

Scenario numbers (``NAME~K`` variants, ``gen:PRESET~K`` generator draws) and episode seeds
(``reset(seed=...)``) are separate axes; each range below is about one of them. Training and
validation / picking draw from their own ranges; reports draw from theirs; the hand-written
out-of-family suite (``recon_env/suite``) is never trained, validated or picked on, and the
hand-written validation set (``recon_env/validation``) is never trained on.
"""

from __future__ import annotations

# NAME~K variants (recon_env.variants): train below 1000, evaluate from 1000 up.
VARIANT_TRAIN = range(0, 1000)
VARIANT_HELDOUT = range(1000, 1_000_000)
# gen:PRESET~K draws (recon_env.generator).
GENERATOR_TRAIN = range(0, 1_000_000)
GENERATOR_VALIDATION = range(1_000_000, 2_000_000)
GENERATOR_REPORT = range(2_000_000, 3_000_000)
# Episode seeds of the hand-written validation set (validation:STEM): picks and trims from the
# start, a configuration's designation from DESIGNATION_FIRST (docs/validation.md). The suite's
# reports fly seeds 0-49.
VALIDATION_SET = range(1_000_000, 2_000_000)
VALIDATION_SET_DESIGNATION_FIRST = 1_100_000
