# Tags of step_block.urdf, which a scene's objects.require_tags selects on (docs/objects.md).
tags: [block, fits]
