<?xml version="1.0" encoding="UTF-8"?>
<!-- The MIME type of MPML3D scripts (shared-mime-info), opened by MPML3D Studio. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-mpml3d">
    <comment>MPML3D presentation script</comment>
    <sub-class-of type="application/xml"/>
    <generic-icon name="text-xml"/>
    <glob pattern="*.mpml3d"/>
    <root-XML namespaceURI="" localName="MPML3D"/>
  </mime-type>
</mime-info>
