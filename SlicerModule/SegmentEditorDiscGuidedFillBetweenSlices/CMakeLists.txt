# The segment-editor effect "Fill between slices (disc-guided)" as a Slicer scripted module
# (only in a Slicer extension build: see the top-level CMakeLists.txt). The effect computes by
# running the CLI module DiscGuidedInterpolation, which the same extension installs: it needs
# no compiled Python module, so it works in an extension built on Slicer's build machines.
set(MODULE_NAME SegmentEditorDiscGuidedFillBetweenSlices)
slicerMacroBuildScriptedModule(
  NAME ${MODULE_NAME}
  SCRIPTS
    ${MODULE_NAME}.py
    ${MODULE_NAME}Lib/__init__.py
    ${MODULE_NAME}Lib/SegmentEditorEffect.py
  RESOURCES
    Resources/Icons/${MODULE_NAME}.png
)
