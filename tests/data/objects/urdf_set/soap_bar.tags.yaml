# Tags of soap_bar.urdf (docs/objects.md).
name: soap_bar
tags: [soap, fits]
