# The segment-editor effect "Fill between slices (disc-guided)": SegmentEditorEffect.py, which
# Slicer loads by its path (see SegmentEditorDiscGuidedFillBetweenSlices.py) and which computes
# with the CLI module DiscGuidedInterpolation.
