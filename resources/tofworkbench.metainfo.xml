<?xml version="1.0" encoding="UTF-8"?>
<!-- AppStream metadata (installed as share/metainfo/; checked by the metainfo test with appstreamcli validate). -->
<component type="desktop-application">
  <id>org.tofworkbench.tofworkbench</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>BSD-3-Clause</project_license>
  <name>ToF Workbench</name>
  <summary>Label Time-of-Flight and colour recordings and train per-pixel random forests</summary>
  <summary xml:lang="de">Time-of-Flight- und Farbaufnahmen annotieren und pixelweise Random Forests trainieren</summary>
  <description>
    <p>
      ToF Workbench turns Time-of-Flight and colour recordings into labelled data and trained
      per-pixel random forests. It shows each frame in 2D and as a 3D point cloud with a linked
      cursor, calibrates the camera rig from checkerboard views, maps colour onto depth with
      occlusion handling, and retrains a forest while you paint labels.
    </p>
    <ul>
      <li>Imports TUM RGB-D, Azure Kinect, NYU Depth v2, SUN RGB-D, UW RGB-D and organized PCD recordings</li>
      <li>Paints labels on depth, colour or the point cloud, with live training and uncertainty maps</li>
      <li>Calibrates one ToF and two colour cameras and checks the ToF depth against board planes</li>
      <li>Evaluates models side by side and exports them with a model card</li>
      <li>Comes with tofcli, the same work on the command line</li>
    </ul>
  </description>
  <launchable type="desktop-id">tofworkbench.desktop</launchable>
  <categories>
    <category>Science</category>
    <category>DataVisualization</category>
  </categories>
  <provides>
    <binary>tofworkbench</binary>
    <binary>tofcli</binary>
  </provides>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-23"/>
  </releases>
</component>
