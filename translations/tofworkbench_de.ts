<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="de_DE">
<context>
    <name>SweepController</name>
    <message>
        <source>%1 s</source>
        <translation>%1 s</translation>
    </message>
    <message>
        <source>%1 min</source>
        <translation>%1 min</translation>
    </message>
    <message>
        <source>%1 h</source>
        <translation>%1 h</translation>
    </message>
</context>
<context>
    <name>startup</name>
    <message>
        <source>ToF Workbench: label Time-of-Flight and colour recordings and train per-pixel random forests.</source>
        <translation>ToF Workbench: Time-of-Flight- und Farbaufnahmen annotieren und pixelweise Random Forests trainieren.</translation>
    </message>
    <message>
        <source>Project or recording folder to open.</source>
        <translation>Zu öffnender Projekt- oder Aufnahmeordner.</translation>
    </message>
    <message>
        <source>Open the demo project (generated on first use).</source>
        <translation>Das Demoprojekt öffnen (wird beim ersten Mal erzeugt).</translation>
    </message>
    <message>
        <source>Render the main window to &lt;file&gt; (PNG) and exit.</source>
        <translation>Das Hauptfenster als &lt;file&gt; (PNG) speichern und beenden.</translation>
    </message>
    <message>
        <source>Frame to show first.</source>
        <translation>Zuerst angezeigtes Bild.</translation>
    </message>
    <message>
        <source>3D colouring: colour, depth, amplitude, ground-truth.</source>
        <translation>3D-Einfärbung: colour, depth, amplitude, ground-truth.</translation>
    </message>
    <message>
        <source>2D stream: %1 (colourN: colour camera N).</source>
        <translation>2D-Datenstrom: %1 (colourN: Farbkamera N).</translation>
    </message>
</context>
<context>
    <name>tof::CoreErrors</name>
    <message>
        <source>file not found</source>
        <translation>Datei nicht gefunden</translation>
    </message>
    <message>
        <source>recording folder not found</source>
        <translation>Aufnahmeordner nicht gefunden</translation>
    </message>
    <message>
        <source>depth image not found</source>
        <translation>Tiefenbild nicht gefunden</translation>
    </message>
    <message>
        <source>cannot open the PCD file</source>
        <translation>die PCD-Datei kann nicht geöffnet werden</translation>
    </message>
    <message>
        <source>not a ToF Workbench project (no project.json)</source>
        <translation>kein ToF-Workbench-Projekt (project.json fehlt)</translation>
    </message>
    <message>
        <source>not a ToF Workbench recording (no %1)</source>
        <translation>keine ToF-Workbench-Aufnahme (%1 fehlt)</translation>
    </message>
    <message>
        <source>nothing to import here: no such file or folder</source>
        <translation>hier gibt es nichts zu importieren: keine solche Datei und kein solcher Ordner</translation>
    </message>
    <message>
        <source>not valid JSON (line %1)</source>
        <translation>kein gültiges JSON (Zeile %1)</translation>
    </message>
    <message>
        <source>missing field &quot;%1&quot;</source>
        <translation>Feld „%1“ fehlt</translation>
    </message>
    <message>
        <source>no import format reads this folder</source>
        <translation>kein Importformat kann diesen Ordner lesen</translation>
    </message>
    <message>
        <source>written by a newer ToF Workbench (%1 version %2; this build reads up to %3)</source>
        <translation>von einer neueren ToF Workbench geschrieben (%1 Version %2; dieser Build liest bis Version %3)</translation>
    </message>
    <message>
        <source>already exists (choose another folder or allow overwriting)</source>
        <translation>existiert bereits (einen anderen Ordner wählen oder Überschreiben erlauben)</translation>
    </message>
    <message>
        <source>exists; allow overwriting to replace it</source>
        <translation>existiert bereits; Überschreiben erlauben, um es zu ersetzen</translation>
    </message>
    <message>
        <source>cannot create folder: %1</source>
        <translation>Ordner kann nicht angelegt werden: %1</translation>
    </message>
    <message>
        <source>cannot create file: %1</source>
        <translation>Datei kann nicht angelegt werden: %1</translation>
    </message>
    <message>
        <source>write failed: %1</source>
        <translation>Schreiben fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>rename failed: %1</source>
        <translation>Umbenennen fehlgeschlagen: %1</translation>
    </message>
</context>
<context>
    <name>tof::CoreTexts</name>
    <message>
        <source>Azure Kinect frames (depth_*.png, ir_*.png, color_*.jpg) with the device&apos;s calibration.json</source>
        <translation>Azure-Kinect-Bilder (depth_*.png, ir_*.png, color_*.jpg) mit der calibration.json des Geräts</translation>
    </message>
    <message>
        <source>Azure Kinect recording (.mkv from k4arecorder): depth, IR and colour tracks, the factory calibration inside</source>
        <translation>Azure-Kinect-Aufnahme (.mkv von k4arecorder): Tiefen-, IR- und Farbspur, darin die Werkskalibrierung</translation>
    </message>
    <message>
        <source>NYU Depth v2 raw frames: Kinect disparity PGM and colour PPM, NYU toolbox calibration</source>
        <translation>NYU-Depth-v2-Rohbilder: Kinect-Disparität als PGM und Farbe als PPM, Kalibrierung der NYU-Toolbox</translation>
    </message>
    <message>
        <source>organized PCD clouds (XYZ, XYZRGB(A), XYZI) through PCL: depth image and intrinsics from the cloud</source>
        <translation>organisierte PCD-Punktwolken (XYZ, XYZRGB(A), XYZI) über PCL: Tiefenbild und Intrinsik aus der Wolke</translation>
    </message>
    <message>
        <source>SUN RGB-D frames: bit-rotated millimetre depth PNG, colour JPEG, intrinsics.txt</source>
        <translation>SUN-RGB-D-Bilder: Tiefen-PNG in Millimetern mit rotierten Bits, Farb-JPEG, intrinsics.txt</translation>
    </message>
    <message>
        <source>TUM RGB-D sequence: rgb.txt and depth.txt, depth PNG in 1/5000 m, pairs by nearest timestamp</source>
        <translation>TUM-RGB-D-Sequenz: rgb.txt und depth.txt, Tiefen-PNG in 1/5000 m, Paare nach nächstem Zeitstempel</translation>
    </message>
    <message>
        <source>University of Washington RGB-D Object / Scenes: *_depth.png, *.png, optional *_mask.png</source>
        <translation>RGB-D Object / Scenes der University of Washington: *_depth.png, *.png, optional *_mask.png</translation>
    </message>
    <message>
        <source>University of Washington RGB-D dataset (depthtoclouds.m: f = 570.3 px, centre 319, 239)</source>
        <translation>RGB-D-Datensatz der University of Washington (depthtoclouds.m: f = 570,3 px, Mitte 319, 239)</translation>
    </message>
    <message>
        <source>TUM RGB-D default for registered depth (fx = fy = 525, cx = 319.5, cy = 239.5; give an intrinsics file for the fr1/fr2/fr3 calibrations)</source>
        <translation>TUM-RGB-D-Vorgabe für registrierte Tiefe (fx = fy = 525, cx = 319,5, cy = 239,5; für die Kalibrierungen fr1/fr2/fr3 eine Intrinsik-Datei angeben)</translation>
    </message>
    <message>
        <source>NYU Depth v2 toolbox calibration (camera_params.m)</source>
        <translation>Kalibrierung der NYU-Depth-v2-Toolbox (camera_params.m)</translation>
    </message>
    <message>
        <source>assumed: PrimeSense defaults (fx = fy = 525 px at 640x480, centred); the source has no intrinsics (give the sensor&apos;s intrinsics)</source>
        <translation>angenommen: PrimeSense-Vorgaben (fx = fy = 525 px bei 640x480, zentriert); die Quelle hat keine Intrinsik (die Intrinsik des Sensors angeben)</translation>
    </message>
    <message>
        <source>given by the user</source>
        <translation>vom Benutzer angegeben</translation>
    </message>
    <message>
        <source>%1, from %2</source>
        <translation>%1, aus %2</translation>
    </message>
    <message>
        <source>%1, from the recording&apos;s calibration.json attachment</source>
        <translation>%1, aus dem Anhang calibration.json der Aufnahme</translation>
    </message>
    <message>
        <source>%1 (%2)</source>
        <translation>%1 (%2)</translation>
    </message>
    <message>
        <source>YCB-Video intrinsic_matrix (%1)</source>
        <translation>YCB-Video-intrinsic_matrix (%1)</translation>
    </message>
    <message>
        <source>recovered from the organized cloud (least squares, %1 px RMS)</source>
        <translation>aus der organisierten Punktwolke gewonnen (kleinste Quadrate, RMS %1 px)</translation>
    </message>
    <message>
        <source>Open3D camera intrinsics</source>
        <translation>Open3D-Kameraintrinsik</translation>
    </message>
    <message>
        <source>PCL grabber intrinsics XML</source>
        <translation>Intrinsik-XML des PCL-Grabbers</translation>
    </message>
    <message>
        <source>3x3 camera matrix</source>
        <translation>3x3-Kameramatrix</translation>
    </message>
    <message>
        <source>ToF Workbench calibration</source>
        <translation>ToF-Workbench-Kalibrierung</translation>
    </message>
    <message>
        <source>YAML intrinsics (fx, fy, cx, cy)</source>
        <translation>YAML-Intrinsik (fx, fy, cx, cy)</translation>
    </message>
    <message>
        <source>%1 depth image(s) have no amplitude image and are left out</source>
        <translation>%1 Tiefenbild(er) ohne Amplitudenbild, ausgelassen</translation>
    </message>
    <message>
        <source>%1 depth image(s) have no colour image and are left out</source>
        <translation>%1 Tiefenbild(er) ohne Farbbild, ausgelassen</translation>
    </message>
    <message>
        <source>%1 depth image(s) have no label image and are left out</source>
        <translation>%1 Tiefenbild(er) ohne Labelbild, ausgelassen</translation>
    </message>
    <message>
        <source>%1 depth image(s) have no confidence image and are left out</source>
        <translation>%1 Tiefenbild(er) ohne Konfidenzbild, ausgelassen</translation>
    </message>
    <message>
        <source>matched by index: %1 files against %2 depth images; the surplus is ignored</source>
        <translation>nach Position zugeordnet: %1 Dateien zu %2 Tiefenbildern; der Überschuss wird ignoriert</translation>
    </message>
    <message>
        <source>the file names hold no timestamps: frames are %1 ms apart (set the frame rate to change it)</source>
        <translation>die Dateinamen enthalten keine Zeitstempel: die Bilder liegen %1 ms auseinander (über die Bildrate änderbar)</translation>
    </message>
    <message>
        <source>importing the first %1 of %2 frames</source>
        <translation>die ersten %1 von %2 Bildern werden importiert</translation>
    </message>
    <message>
        <source>%1 depth frames have no colour frame close in time</source>
        <translation>%1 Tiefenbilder haben kein zeitlich nahes Farbbild</translation>
    </message>
    <message>
        <source>ClearGrasp: the raw D435 depth (holes where the transparent objects are); the opaque replicas&apos; depth, the dataset&apos;s truth, imports with --depth &quot;*-opaque-depth-img.exr&quot;</source>
        <translation>ClearGrasp: die rohe D435-Tiefe (Löcher, wo die transparenten Objekte sind); die Tiefe der undurchsichtigen Nachbildungen, die Referenz des Datensatzes, importiert --depth &quot;*-opaque-depth-img.exr&quot;</translation>
    </message>
    <message>
        <source>the calibration has no colour camera: the colour track is left out</source>
        <translation>die Kalibrierung hat keine Farbkamera: die Farbspur wird ausgelassen</translation>
    </message>
    <message>
        <source>%1 depth images have no colour image within half a frame and are left out</source>
        <translation>%1 Tiefenbilder haben innerhalb eines halben Bildes kein Farbbild, ausgelassen</translation>
    </message>
    <message>
        <source>%1 colour images have no depth image near them</source>
        <translation>%1 Farbbilder haben kein nahes Tiefenbild</translation>
    </message>
    <message>
        <source>frames paired by rgbd.match; %1 ms apart (set the frame rate to change it)</source>
        <translation>Bilder nach rgbd.match gepaart; %1 ms auseinander (über die Bildrate änderbar)</translation>
    </message>
    <message>
        <source>no intrinsics in the source: assuming PrimeSense defaults; give your sensor&apos;s intrinsics</source>
        <translation>keine Intrinsik in der Quelle: PrimeSense-Vorgaben angenommen; die Intrinsik Ihres Sensors angeben</translation>
    </message>
    <message>
        <source>colour is %1, depth %2, and there is no colour calibration: assuming both see the same field of view</source>
        <translation>Farbe ist %1, Tiefe %2, und es gibt keine Farbkalibrierung: es wird angenommen, dass beide dasselbe Sichtfeld sehen</translation>
    </message>
    <message>
        <source>label images are masks: 0 is &quot;background&quot;, %1 &quot;%2&quot; (give a class file to name them otherwise)</source>
        <translation>Labelbilder sind Masken: 0 ist „background“, %1 „%2“ (für andere Namen eine Klassendatei angeben)</translation>
    </message>
    <message>
        <source>depth images are 32-bit float: read as metres</source>
        <translation>Tiefenbilder sind 32-Bit-Gleitkomma: als Meter gelesen</translation>
    </message>
    <message>
        <source>the cloud&apos;s points do not project onto their grid positions like a pinhole camera (%1 px RMS): depth and intrinsics are approximate</source>
        <translation>die Punkte der Wolke fallen nicht wie bei einer Lochkamera auf ihre Rasterpositionen (RMS %1 px): Tiefe und Intrinsik sind nur angenähert</translation>
    </message>
    <message>
        <source>%1 of %2 depth and %3 of %4 colour images have no partner within %5 ms and are left out</source>
        <translation>%1 von %2 Tiefen- und %3 von %4 Farbbildern haben innerhalb von %5 ms keinen Partner, ausgelassen</translation>
    </message>
    <message>
        <source>YCB-Video frames: depth = value / factor_depth (%1) and the camera from the %2 -meta.mat files (all agree)</source>
        <translation>YCB-Video-Bilder: Tiefe = Wert / factor_depth (%1) und die Kamera aus den %2 -meta.mat-Dateien (alle stimmen überein)</translation>
    </message>
    <message>
        <source>empty image</source>
        <translation>leeres Bild</translation>
    </message>
    <message>
        <source>no %1 board found (is all of it in view, and the corner count right?): %2 saw no board</source>
        <translation>kein %1-Brett gefunden (ist es ganz im Bild, und stimmt die Eckenzahl?): %2 sahen kein Brett</translation>
    </message>
    <message>
        <source>no usable %1 board: %2</source>
        <translation>kein brauchbares %1-Brett: %2</translation>
    </message>
    <message>
        <source>%1; otherwise %2 saw no board</source>
        <translation>%1; sonst sahen %2 kein Brett</translation>
    </message>
    <message>
        <source>%1 found corners, but %2</source>
        <translation>%1 fand Ecken, aber %2</translation>
    </message>
    <message>
        <source>OpenCV&apos;s sector-based and classic detectors at %1</source>
        <translation>OpenCVs sektorbasierter und klassischer Detektor bei %1</translation>
    </message>
    <message>
        <source>OpenCV&apos;s classic detector at %1</source>
        <translation>OpenCVs klassischer Detektor bei %1</translation>
    </message>
    <message>
        <source>%1, with and without local contrast equalisation (CLAHE)</source>
        <translation>%1, mit und ohne lokalen Kontrastausgleich (CLAHE)</translation>
    </message>
    <message>
        <source>the sector-based detector at %1</source>
        <translation>der sektorbasierte Detektor bei %1</translation>
    </message>
    <message>
        <source>the sector-based detector at %1 after CLAHE</source>
        <translation>der sektorbasierte Detektor bei %1 nach CLAHE</translation>
    </message>
    <message>
        <source>the classic detector at %1</source>
        <translation>der klassische Detektor bei %1</translation>
    </message>
    <message>
        <source>the classic detector at %1 after CLAHE</source>
        <translation>der klassische Detektor bei %1 nach CLAHE</translation>
    </message>
    <message>
        <source>they do not lie on a regular grid</source>
        <translation>sie liegen nicht auf einem regelmäßigen Raster</translation>
    </message>
    <message>
        <source>a corner is off the line of its neighbours (glare, a saturated speck or something in front of the board)</source>
        <translation>eine Ecke liegt neben der Linie ihrer Nachbarn (Spiegelung, ein übersteuerter Fleck oder etwas vor dem Brett)</translation>
    </message>
    <message>
        <source>they do not enclose alternately black and white squares (does the board have %1 inner corners?)</source>
        <translation>sie umschließen nicht abwechselnd schwarze und weiße Felder (hat das Brett %1 innere Ecken?)</translation>
    </message>
    <message>
        <source>the pattern carries on beyond them: they are %1 corners inside a bigger board (count its inner corners)</source>
        <translation>das Muster setzt sich über sie hinaus fort: es sind %1 Ecken in einem größeren Brett (seine inneren Ecken zählen)</translation>
    </message>
    <message>
        <source>%1, %2</source>
        <translation>%1, %2</translation>
    </message>
    <message>
        <source>%1 and %2</source>
        <translation>%1 und %2</translation>
    </message>
    <message>
        <source>%1; %2</source>
        <translation>%1; %2</translation>
    </message>
    <message>
        <source>Azure Kinect factory calibration (depth %1, colour %2)</source>
        <translation>Azure-Kinect-Werkskalibrierung (Tiefe %1, Farbe %2)</translation>
    </message>
    <message>
        <source>Azure Kinect factory calibration (depth %1)</source>
        <translation>Azure-Kinect-Werkskalibrierung (Tiefe %1)</translation>
    </message>
    <message>
        <source>autolab perception intrinsics (_fx, _fy, _cx, _cy)</source>
        <translation>Intrinsik von autolab perception (_fx, _fy, _cx, _cy)</translation>
    </message>
    <message>
        <source>JSON intrinsics (fx, fy, x_offset, y_offset)</source>
        <translation>JSON-Intrinsik (fx, fy, x_offset, y_offset)</translation>
    </message>
    <message>
        <source>JSON intrinsics (fx, fy, cx, cy)</source>
        <translation>JSON-Intrinsik (fx, fy, cx, cy)</translation>
    </message>
</context>
<context>
    <name>tof::widgets::CalibrationPanel</name>
    <message>
        <source>Board and model</source>
        <translation>Brett und Modell</translation>
    </message>
    <message>
        <source>Inner corners along a row of the board</source>
        <translation>Innere Ecken entlang einer Zeile des Bretts</translation>
    </message>
    <message>
        <source>Inner corners along a column of the board</source>
        <translation>Innere Ecken entlang einer Spalte des Bretts</translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source>5 coefficients (k1 k2 p1 p2 k3)</source>
        <translation>5 Koeffizienten (k1 k2 p1 p2 k3)</translation>
    </message>
    <message>
        <source>Rational (8 coefficients)</source>
        <translation>Rational (8 Koeffizienten)</translation>
    </message>
    <message>
        <source>Fix principal point at the image centre</source>
        <translation>Hauptpunkt in der Bildmitte festhalten</translation>
    </message>
    <message>
        <source>Fix aspect ratio (fx = fy)</source>
        <translation>Seitenverhältnis festhalten (fx = fy)</translation>
    </message>
    <message>
        <source>Inner corners</source>
        <translation>Innere Ecken</translation>
    </message>
    <message>
        <source>Square</source>
        <translation>Feld</translation>
    </message>
    <message>
        <source>Distortion</source>
        <translation>Verzeichnung</translation>
    </message>
    <message>
        <source>Find Boards and Calibrate</source>
        <translation>Bretter suchen und kalibrieren</translation>
    </message>
    <message>
        <source>Save Rig...</source>
        <translation>Kamerasystem speichern...</translation>
    </message>
    <message>
        <source>Choose a checkerboard recording.</source>
        <translation>Wählen Sie eine Schachbrett-Aufnahme.</translation>
    </message>
    <message>
        <source>Camera whose results are shown</source>
        <translation>Kamera, deren Ergebnisse gezeigt werden</translation>
    </message>
    <message>
        <source>Parameter</source>
        <translation>Parameter</translation>
    </message>
    <message>
        <source>Value</source>
        <translation>Wert</translation>
    </message>
    <message>
        <source>± 1 sigma</source>
        <translation>± 1 Sigma</translation>
    </message>
    <message>
        <source>Coverage</source>
        <translation>Abdeckung</translation>
    </message>
    <message>
        <source>X</source>
        <translation>X</translation>
    </message>
    <message>
        <source>Y</source>
        <translation>Y</translation>
    </message>
    <message>
        <source>Size</source>
        <translation>Größe</translation>
    </message>
    <message>
        <source>Skew</source>
        <translation>Schräge</translation>
    </message>
    <message>
        <source>How much of each range the views span (as ROS camera_calibration shows it)</source>
        <translation>Wie viel jedes Bereichs die Ansichten abdecken (wie ROS camera_calibration es zeigt)</translation>
    </message>
    <message>
        <source>Save Calibrated Rig</source>
        <translation>Kalibriertes Kamerasystem speichern</translation>
    </message>
    <message>
        <source>Rig calibration (*.json)</source>
        <translation>Kalibrierung des Kamerasystems (*.json)</translation>
    </message>
    <message>
        <source>Recording: %1</source>
        <translation>Aufnahme: %1</translation>
    </message>
    <message>
        <source>Finding the board</source>
        <translation>Brett wird gesucht</translation>
    </message>
    <message>
        <source>Calibrating</source>
        <translation>Kalibrierung läuft</translation>
    </message>
    <message>
        <source>%1: RMS %2 px from %3 views
</source>
        <translation>%1: RMS %2 px aus %3 Ansichten
</translation>
    </message>
    <message>
        <source>Joint refinement: RMS %1 px</source>
        <translation>Gemeinsame Verfeinerung: RMS %1 px</translation>
    </message>
    <message>
        <source>used</source>
        <translation>verwendet</translation>
    </message>
    <message>
        <source>outlier</source>
        <translation>Ausreißer</translation>
    </message>
    <message>
        <source>rejected</source>
        <translation>verworfen</translation>
    </message>
    <message>
        <source>View %1</source>
        <translation>Ansicht %1</translation>
    </message>
    <message>
        <source>Saved the rig to %1</source>
        <translation>Kamerasystem nach %1 gespeichert</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <source>Stop the running step; the last result stays</source>
        <translation>Den laufenden Schritt anhalten; das letzte Ergebnis bleibt</translation>
    </message>
    <message>
        <source>The cameras (ToF orange, colour blue and green) and the board in every view; the shown view in yellow</source>
        <translation>Die Kameras (ToF orange, Farbe blau und grün) und das Brett in jeder Ansicht; die gezeigte Ansicht gelb</translation>
    </message>
    <message>
        <source>Check ToF Depth</source>
        <translation>ToF-Tiefe prüfen</translation>
    </message>
    <message>
        <source>Compare the ToF depths on the boards with the planes the colour camera sees, and fit a correction</source>
        <translation>Die ToF-Tiefen auf den Brettern mit den Ebenen vergleichen, die die Farbkamera sieht, und eine Korrektur anpassen</translation>
    </message>
    <message>
        <source>Export OpenCV and ROS YAML...</source>
        <translation>OpenCV- und ROS-YAML exportieren...</translation>
    </message>
    <message>
        <source>One OpenCV FileStorage file and one ROS camera_info file per camera</source>
        <translation>Je Kamera eine OpenCV-FileStorage-Datei und eine ROS-camera_info-Datei</translation>
    </message>
    <message>
        <source>Export Camera YAML Files</source>
        <translation>YAML-Dateien der Kameras exportieren</translation>
    </message>
    <message>
        <source>Checking ToF depth</source>
        <translation>ToF-Tiefe wird geprüft</translation>
    </message>
    <message>
        <source>ToF depth on the boards (%1 views): mean %2 mm, RMS %3 mm; with the fitted correction %4 mm, RMS %5 mm
</source>
        <translation>ToF-Tiefe auf den Brettern (%1 Ansichten): Mittel %2 mm, RMS %3 mm; mit der angepassten Korrektur %4 mm, RMS %5 mm
</translation>
    </message>
    <message>
        <source>  %1 m: %2 mm
</source>
        <translation>  %1 m: %2 mm
</translation>
    </message>
    <message>
        <source>Save Rig stores the correction.</source>
        <translation>„Kamerasystem speichern“ speichert die Korrektur.</translation>
    </message>
    <message>
        <source>Mean ToF depth minus board plane per pixel: blue reads short, red long (+-2 cm)</source>
        <translation>Mittlere ToF-Tiefe minus Brettebene je Pixel: blau zu kurz, rot zu lang (±2 cm)</translation>
    </message>
    <message>
        <source>Exported %1 cameras to %2</source>
        <translation>%1 Kameras nach %2 exportiert</translation>
    </message>
    <message>
        <source>Still calibrating; click again when it has finished.</source>
        <translation>Die Kalibrierung läuft noch; klicken Sie erneut, wenn sie fertig ist.</translation>
    </message>
    <message>
        <source>Calibrate from Images...</source>
        <translation>Aus Bildern kalibrieren...</translation>
    </message>
    <message>
        <source>Calibrate one camera, or a stereo pair, from image files (select both cameras&apos; files, e.g. left*.jpg and right*.jpg, to calibrate the pair)</source>
        <translation>Eine Kamera oder ein Stereopaar aus Bilddateien kalibrieren (für das Paar die Dateien beider Kameras wählen, z. B. left*.jpg und right*.jpg)</translation>
    </message>
    <message>
        <source>Use for the Project&apos;s Recordings</source>
        <translation>Für die Aufnahmen des Projekts verwenden</translation>
    </message>
    <message>
        <source>Replace the calibration of every recording of this rig in the project (same camera sizes) with this one; each recording keeps its previous calibration as calibration.previous.json</source>
        <translation>Die Kalibrierung jeder Aufnahme dieses Rigs im Projekt (gleiche Kameragrößen) durch diese ersetzen; jede Aufnahme behält die vorige als calibration.previous.json</translation>
    </message>
    <message>
        <source>Checkerboard images</source>
        <translation>Schachbrettbilder</translation>
    </message>
    <message>
        <source>Images (*.png *.jpg *.jpeg *.tif *.tiff *.bmp *.pgm)</source>
        <translation>Bilder (*.png *.jpg *.jpeg *.tif *.tiff *.bmp *.pgm)</translation>
    </message>
    <message numerus="yes">
        <source>%n image(s) of one camera</source>
        <translation>
            <numerusform>%n Bild einer Kamera</numerusform>
            <numerusform>%n Bilder einer Kamera</numerusform>
        </translation>
    </message>
    <message numerus="yes">
        <source>%n view(s) of a stereo pair</source>
        <translation>
            <numerusform>%n Ansicht eines Stereopaars</numerusform>
            <numerusform>%n Ansichten eines Stereopaars</numerusform>
        </translation>
    </message>
    <message>
        <source>No checkerboard recording or images chosen.</source>
        <translation>Keine Schachbrettaufnahme und keine Bilder gewählt.</translation>
    </message>
    <message>
        <source>the ToF camera</source>
        <translation>der ToF-Kamera</translation>
    </message>
    <message>
        <source>%1 sits at (%2, %3, %4) mm from %5
</source>
        <translation>%1 sitzt bei (%2, %3, %4) mm von %5
</translation>
    </message>
    <message>
        <source>RMS (px)</source>
        <translation>RMS (px)</translation>
    </message>
    <message>
        <source>Reprojection error per view</source>
        <translation>Rückprojektionsfehler je Ansicht</translation>
    </message>
    <message>
        <source>Click a bar to reject the view, or to restore a rejected one.</source>
        <translation>Einen Balken anklicken, um die Ansicht zu verwerfen oder eine verworfene zurückzuholen.</translation>
    </message>
</context>
<context>
    <name>tof::widgets::ClassifierComparison</name>
    <message>
        <source>Compare Object Classifiers</source>
        <translation>Objektklassifikatoren vergleichen</translation>
    </message>
    <message>
        <source>A synthetic object-views recording or a UW RGB-D Object folder</source>
        <translation>Eine synthetische Objektansichten-Aufnahme oder ein UW-RGB-D-Object-Ordner</translation>
    </message>
    <message>
        <source>Labelled object views: a UW RGB-D Object folder (root, category or instance), a synthetic object-views or tabletop-objects recording, or a UW RGB-D Scenes folder (objects found by segmentation)</source>
        <translation>Gelabelte Objektansichten: ein UW-RGB-D-Object-Ordner (Wurzel, Kategorie oder Instanz), eine synthetische Aufnahme object-views oder tabletop-objects oder ein UW-RGB-D-Scenes-Ordner (Objekte durch Segmentierung gefunden)</translation>
    </message>
    <message>
        <source>Browse...</source>
        <translation>Durchsuchen...</translation>
    </message>
    <message>
        <source>Truth masks</source>
        <translation>Referenzmasken</translation>
    </message>
    <message>
        <source>Segmented objects</source>
        <translation>Segmentierte Objekte</translation>
    </message>
    <message>
        <source>Each view&apos;s object: its truth mask, or what segmentation finds on it</source>
        <translation>Das Objekt jeder Ansicht: seine Referenzmaske oder das, was die Segmentierung darin findet</translation>
    </message>
    <message>
        <source>by instance</source>
        <translation>nach Instanz</translation>
    </message>
    <message>
        <source>by view</source>
        <translation>nach Ansicht</translation>
    </message>
    <message>
        <source>by frame range</source>
        <translation>nach Bildbereich</translation>
    </message>
    <message>
        <source>Instance: views of one object never on both sides; view: one instance per class; frame range: contiguous frame blocks of a video</source>
        <translation>Instanz: Ansichten eines Objekts nie auf beiden Seiten; Ansicht: eine Instanz je Klasse; Bildbereich: zusammenhängende Bildblöcke eines Videos</translation>
    </message>
    <message>
        <source>k-NN (seed 001)</source>
        <translation>k-NN (Seed 001)</translation>
    </message>
    <message>
        <source>Random forest</source>
        <translation>Random Forest</translation>
    </message>
    <message>
        <source>Run</source>
        <translation>Starten</translation>
    </message>
    <message>
        <source>Choose labelled views and press Run.</source>
        <translation>Gelabelte Ansichten wählen und Starten drücken.</translation>
    </message>
    <message>
        <source>Accuracy (class average) in %; click a cell for its confusion matrix</source>
        <translation>Genauigkeit (Klassenmittel) in %; eine Zelle anklicken für ihre Konfusionsmatrix</translation>
    </message>
    <message>
        <source>Confusion matrix: rows are the true class, columns the predicted one, in % of the row</source>
        <translation>Konfusionsmatrix: Zeilen sind die wahre Klasse, Spalten die vorhergesagte, in % der Zeile</translation>
    </message>
    <message>
        <source>Descriptors kept and dropped by the k-NN</source>
        <translation>Vom k-NN behaltene und verworfene Deskriptoren</translation>
    </message>
    <message>
        <source>Views</source>
        <translation>Ansichten</translation>
    </message>
    <message>
        <source>Objects</source>
        <translation>Objekte</translation>
    </message>
    <message>
        <source>Folds</source>
        <translation>Folds</translation>
    </message>
    <message>
        <source>Descriptor sets</source>
        <translation>Deskriptorsätze</translation>
    </message>
    <message>
        <source>Classifiers</source>
        <translation>Klassifikatoren</translation>
    </message>
    <message>
        <source>Run the comparison, then click a cell.</source>
        <translation>Den Vergleich starten, dann eine Zelle anklicken.</translation>
    </message>
    <message>
        <source>Labelled Object Views</source>
        <translation>Gelabelte Objektansichten</translation>
    </message>
    <message>
        <source>Stop</source>
        <translation>Anhalten</translation>
    </message>
    <message>
        <source>Choose the labelled views first.</source>
        <translation>Zuerst die gelabelten Ansichten wählen.</translation>
    </message>
    <message>
        <source>Check at least one descriptor set.</source>
        <translation>Mindestens einen Deskriptorsatz ankreuzen.</translation>
    </message>
    <message>
        <source>Check at least one classifier.</source>
        <translation>Mindestens einen Klassifikator ankreuzen.</translation>
    </message>
    <message>
        <source>Reading the views of %1</source>
        <translation>Die Ansichten von %1 werden gelesen</translation>
    </message>
    <message>
        <source>Comparing object classifiers</source>
        <translation>Objektklassifikatoren werden verglichen</translation>
    </message>
    <message>
        <source>Stopped: the table shown is the previous one.</source>
        <translation>Angehalten: die gezeigte Tabelle ist die vorige.</translation>
    </message>
    <message>
        <source>Comparison failed: %1</source>
        <translation>Vergleich fehlgeschlagen: %1</translation>
    </message>
    <message numerus="yes">
        <source>%n view(s) of %1 in %2 s</source>
        <translation>
            <numerusform>%n Ansicht von %1 in %2 s</numerusform>
            <numerusform>%n Ansichten von %1 in %2 s</numerusform>
        </translation>
    </message>
    <message>
        <source>%1 folds over %2 groups</source>
        <translation>%1 Folds über %2 Gruppen</translation>
    </message>
    <message>
        <source>k-NN</source>
        <translation>k-NN</translation>
    </message>
    <message>
        <source>Forest</source>
        <translation>Forest</translation>
    </message>
    <message>
        <source>%1 of %2 views right; class average %3 %; %4 s</source>
        <translation>%1 von %2 Ansichten richtig; Klassenmittel %3 %; %4 s</translation>
    </message>
    <message>
        <source>No cell.</source>
        <translation>Keine Zelle.</translation>
    </message>
    <message>
        <source>%1 with the %2: %3 % right (%4 of %5), class average %6 %</source>
        <translation>%1 mit %2: %3 % richtig (%4 von %5), Klassenmittel %6 %</translation>
    </message>
    <message>
        <source>forest</source>
        <translation>Forest</translation>
    </message>
    <message numerus="yes">
        <source>%n view(s) undecided</source>
        <translation>
            <numerusform>%n Ansicht unentschieden</numerusform>
            <numerusform>%n Ansichten unentschieden</numerusform>
        </translation>
    </message>
    <message numerus="yes">
        <source>%n view(s)</source>
        <translation>
            <numerusform>%n Ansicht</numerusform>
            <numerusform>%n Ansichten</numerusform>
        </translation>
    </message>
    <message>
        <source>The forest uses every descriptor: nothing is dropped</source>
        <translation>Der Forest nutzt jeden Deskriptor: nichts wird verworfen</translation>
    </message>
    <message numerus="yes">
        <source>Descriptors the k-NN kept and dropped over %n test view(s)</source>
        <translation>
            <numerusform>Deskriptoren, die der k-NN über %n Testansicht behielt und verwarf</numerusform>
            <numerusform>Deskriptoren, die der k-NN über %n Testansichten behielt und verwarf</numerusform>
        </translation>
    </message>
    <message>
        <source>kept</source>
        <translation>behalten</translation>
    </message>
    <message>
        <source>dropped</source>
        <translation>verworfen</translation>
    </message>
    <message>
        <source>A recording whose objects it classifies</source>
        <translation>Eine Aufnahme, deren Objekte es klassifiziert</translation>
    </message>
    <message>
        <source>Reliability over Recording</source>
        <translation>Zuverlässigkeit über Aufnahme</translation>
    </message>
    <message>
        <source>Model</source>
        <translation>Modell</translation>
    </message>
    <message>
        <source>Recording</source>
        <translation>Aufnahme</translation>
    </message>
    <message>
        <source>objects</source>
        <translation>Objekte</translation>
    </message>
    <message>
        <source>Classifying the objects of %1</source>
        <translation>Objekte von %1 werden klassifiziert</translation>
    </message>
    <message>
        <source>Reliability over a recording</source>
        <translation>Zuverlässigkeit über eine Aufnahme</translation>
    </message>
    <message>
        <source>Stopped.</source>
        <translation>Angehalten.</translation>
    </message>
    <message>
        <source>Reliability failed: %1</source>
        <translation>Zuverlässigkeit fehlgeschlagen: %1</translation>
    </message>
    <message numerus="yes">
        <source>Descriptors the k-NN kept and dropped over %n object(s) of %1</source>
        <translation>
            <numerusform>Vom k-NN behaltene und verworfene Deskriptoren über %n Objekt von %1</numerusform>
            <numerusform>Vom k-NN behaltene und verworfene Deskriptoren über %n Objekte von %1</numerusform>
        </translation>
    </message>
    <message>
        <source>%1 dropped</source>
        <translation>%1 verworfen</translation>
    </message>
    <message>
        <source>frame %1</source>
        <translation>Bild %1</translation>
    </message>
    <message numerus="yes">
        <source>Reliability over %1: %2 frame(s), %n object(s)</source>
        <translation>
            <numerusform>Zuverlässigkeit über %1: %2 Bild(er), %n Objekt</numerusform>
            <numerusform>Zuverlässigkeit über %1: %2 Bild(er), %n Objekte</numerusform>
        </translation>
    </message>
    <message>
        <source>A k-NN object model (tofcli objects train); empty: one learnt from the views above</source>
        <translation>Ein k-NN-Objektmodell (tofcli objects train); leer: eines, das aus den Ansichten oben gelernt wird</translation>
    </message>
    <message>
        <source>Segment every frame of the recording, classify its objects with the k-NN model (without one: a k-NN learnt from the views above on the set of the cell shown) and count the descriptors it kept and dropped</source>
        <translation>Jedes Bild der Aufnahme segmentieren, seine Objekte mit dem k-NN-Modell klassifizieren (ohne Modell: ein k-NN, das aus den Ansichten oben auf dem Satz der gezeigten Zelle gelernt wird) und die behaltenen und verworfenen Deskriptoren zählen</translation>
    </message>
    <message>
        <source>Choose a recording for the reliability.</source>
        <translation>Für die Zuverlässigkeit eine Aufnahme wählen.</translation>
    </message>
    <message>
        <source>Choose a k-NN object model, or views and a descriptor set above to learn one from, and a recording.</source>
        <translation>Ein k-NN-Objektmodell wählen, oder oben Ansichten und einen Deskriptorsatz, aus denen eines gelernt wird, und eine Aufnahme.</translation>
    </message>
    <message>
        <source>Learning a k-NN on %1 from the views of %2</source>
        <translation>Ein k-NN auf %1 wird aus den Ansichten von %2 gelernt</translation>
    </message>
    <message numerus="yes">
        <source>; k-NN on %1 learnt from %n view(s) of the source</source>
        <translation>
            <numerusform>; k-NN auf %1, gelernt aus %n Ansicht der Quelle</numerusform>
            <numerusform>; k-NN auf %1, gelernt aus %n Ansichten der Quelle</numerusform>
        </translation>
    </message>
</context>
<context>
    <name>tof::widgets::EvaluationPanel</name>
    <message>
        <source>Evaluate</source>
        <translation>Auswerten</translation>
    </message>
    <message>
        <source>Predict every frame with ground truth that has no painted labels with both models and compare</source>
        <translation>Jedes Bild mit Ground Truth ohne gemalte Labels mit beiden Modellen vorhersagen und vergleichen</translation>
    </message>
    <message>
        <source>Choose two models of the project and evaluate them on its ground truth.</source>
        <translation>Wählen Sie zwei Modelle des Projekts und werten Sie sie auf seiner Ground Truth aus.</translation>
    </message>
    <message>
        <source>Model A</source>
        <translation>Modell A</translation>
    </message>
    <message>
        <source>Model B</source>
        <translation>Modell B</translation>
    </message>
    <message>
        <source>Confusion matrix: rows are the true class, columns the predicted one, in % of the row</source>
        <translation>Konfusionsmatrix: Zeilen sind die wahre Klasse, Spalten die vorhergesagte, in % der Zeile</translation>
    </message>
    <message>
        <source>A</source>
        <translation>A</translation>
    </message>
    <message>
        <source>B</source>
        <translation>B</translation>
    </message>
    <message>
        <source>Confusion of A (true rows, predicted columns)</source>
        <translation>Konfusion von A (wahre Zeilen, vorhergesagte Spalten)</translation>
    </message>
    <message>
        <source>Confusion of B</source>
        <translation>Konfusion von B</translation>
    </message>
    <message>
        <source>Train a forest first: the project keeps every model it trains.</source>
        <translation>Trainieren Sie zuerst einen Wald: Das Projekt behält jedes trainierte Modell.</translation>
    </message>
    <message>
        <source>%1 pixels</source>
        <translation>%1 Pixel</translation>
    </message>
    <message>
        <source>Global accuracy</source>
        <translation>Globale Genauigkeit</translation>
    </message>
    <message>
        <source>Class-average accuracy</source>
        <translation>Klassengemittelte Genauigkeit</translation>
    </message>
    <message>
        <source>Global accuracy without background</source>
        <translation>Globale Genauigkeit ohne Hintergrund</translation>
    </message>
    <message>
        <source>Class-average accuracy without background</source>
        <translation>Klassengemittelte Genauigkeit ohne Hintergrund</translation>
    </message>
    <message>
        <source>Mean IoU</source>
        <translation>Mittlere IoU</translation>
    </message>
    <message>
        <source>%1: accuracy</source>
        <translation>%1: Genauigkeit</translation>
    </message>
    <message>
        <source>%1: IoU</source>
        <translation>%1: IoU</translation>
    </message>
    <message>
        <source>B - A</source>
        <translation>B - A</translation>
    </message>
    <message>
        <source>Model B&apos;s figure minus model A&apos;s, in percentage points</source>
        <translation>Wert von Modell B minus Wert von Modell A, in Prozentpunkten</translation>
    </message>
</context>
<context>
    <name>tof::widgets::FrameBrowser</name>
    <message>
        <source>Frame %1   %2 s</source>
        <translation>Bild %1   %2 s</translation>
    </message>
    <message>
        <source>ToF timestamp: %1 ns</source>
        <translation>ToF-Zeitstempel: %1 ns</translation>
    </message>
    <message>
        <source>Colour %1: %2 ns (%3 ms after ToF)</source>
        <translation>Farbe %1: %2 ns (%3 ms nach ToF)</translation>
    </message>
    <message>
        <source>Scrub through the recording</source>
        <translation>Durch die Aufnahme blättern</translation>
    </message>
    <message>
        <source>No recording</source>
        <translation>Keine Aufnahme</translation>
    </message>
    <message numerus="yes">
        <source>%n frame(s)</source>
        <translation>
            <numerusform>%n Bild</numerusform>
            <numerusform>%n Bilder</numerusform>
        </translation>
    </message>
    <message>
        <source>ToF %1 s</source>
        <translation>ToF %1 s</translation>
    </message>
    <message>
        <source>colour %1: %2 ms from ToF</source>
        <translation>Farbe %1: %2 ms nach ToF</translation>
    </message>
</context>
<context>
    <name>tof::widgets::FrameImageView</name>
    <message>
        <source>Wheel: zoom, drag: pan, double-click: fit</source>
        <translation>Mausrad: zoomen, Ziehen: verschieben, Doppelklick: einpassen</translation>
    </message>
    <message>
        <source>No frame</source>
        <translation>Kein Bild</translation>
    </message>
</context>
<context>
    <name>tof::widgets::ImportDialog</name>
    <message>
        <source>Import Recording</source>
        <translation>Aufnahme importieren</translation>
    </message>
    <message>
        <source>Folder...</source>
        <translation>Ordner...</translation>
    </message>
    <message>
        <source>Source</source>
        <translation>Quelle</translation>
    </message>
    <message>
        <source>How to read it (leave empty to detect)</source>
        <translation>Wie sie gelesen wird (leer lassen zum Erkennen)</translation>
    </message>
    <message>
        <source>Detect automatically</source>
        <translation>Automatisch erkennen</translation>
    </message>
    <message>
        <source>Format</source>
        <translation>Format</translation>
    </message>
    <message>
        <source>detected</source>
        <translation>erkannt</translation>
    </message>
    <message>
        <source>Depth files</source>
        <translation>Tiefendateien</translation>
    </message>
    <message>
        <source>A file pattern; &apos;*&apos; marks the part that names the frame, e.g. depth/*.png or *_depth.png</source>
        <translation>Ein Dateimuster; &apos;*&apos; steht für den Teil, der das Bild benennt, z. B. depth/*.png oder *_depth.png</translation>
    </message>
    <message>
        <source>Colour files</source>
        <translation>Farbdateien</translation>
    </message>
    <message>
        <source>e.g. rgb/*.png or *_color.jpg</source>
        <translation>z. B. rgb/*.png oder *_color.jpg</translation>
    </message>
    <message>
        <source>Amplitude / IR files</source>
        <translation>Amplituden-/IR-Dateien</translation>
    </message>
    <message>
        <source>e.g. ir/*.png</source>
        <translation>z. B. ir/*.png</translation>
    </message>
    <message>
        <source>Label images</source>
        <translation>Labelbilder</translation>
    </message>
    <message>
        <source>Palette PNG or 8/16-bit class indices, e.g. labels/*.png</source>
        <translation>Paletten-PNG oder 8/16-Bit-Klassenindizes, z. B. labels/*.png</translation>
    </message>
    <message>
        <source>Class names</source>
        <translation>Klassennamen</translation>
    </message>
    <message>
        <source>JSON {&quot;255&quot;: &quot;apple&quot;} or lines &quot;255 apple&quot;; a name &apos;unlabelled&apos; maps to no label</source>
        <translation>JSON {&quot;255&quot;: &quot;apple&quot;} oder Zeilen &quot;255 apple&quot;; der Name &apos;unlabelled&apos; bedeutet kein Label</translation>
    </message>
    <message>
        <source>Intrinsics file</source>
        <translation>Datei mit Intrinsik</translation>
    </message>
    <message>
        <source>Open3D JSON, Azure Kinect calibration.json, PCL grabber XML, a 3x3 K matrix or a ToF Workbench calibration</source>
        <translation>Open3D-JSON, Azure-Kinect-calibration.json, PCL-Grabber-XML, eine 3x3-K-Matrix oder eine ToF-Workbench-Kalibrierung</translation>
    </message>
    <message>
        <source>fx, fy, cx, cy</source>
        <translation>fx, fy, cx, cy</translation>
    </message>
    <message>
        <source>The depth camera&apos;s intrinsics in pixels, overriding everything else</source>
        <translation>Die Intrinsik der Tiefenkamera in Pixeln; hat Vorrang vor allem anderen</translation>
    </message>
    <message>
        <source>format&apos;s own</source>
        <translation>des Formats</translation>
    </message>
    <message>
        <source>Metres per unit of a 16-bit depth image (0.001 for millimetres, 0.0002 for TUM)</source>
        <translation>Meter pro Einheit eines 16-Bit-Tiefenbilds (0,001 für Millimeter, 0,0002 für TUM)</translation>
    </message>
    <message>
        <source>Depth scale (m per unit)</source>
        <translation>Tiefenskala (m pro Einheit)</translation>
    </message>
    <message>
        <source> ms</source>
        <translation> ms</translation>
    </message>
    <message>
        <source>TUM: the largest time between a depth and a colour image that still pairs them</source>
        <translation>TUM: der größte Abstand zwischen Tiefen- und Farbbild, der sie noch paart</translation>
    </message>
    <message>
        <source>Largest time gap</source>
        <translation>Größter Zeitabstand</translation>
    </message>
    <message>
        <source>Frame rate for the timestamps of sources that have none</source>
        <translation>Bildrate für die Zeitstempel von Quellen ohne Zeitstempel</translation>
    </message>
    <message>
        <source>Frames per second</source>
        <translation>Bilder pro Sekunde</translation>
    </message>
    <message>
        <source>Pair streams by position, not by name</source>
        <translation>Ströme nach Position paaren, nicht nach Namen</translation>
    </message>
    <message>
        <source>Choose a source: what is found appears here before anything is written.</source>
        <translation>Wählen Sie eine Quelle: Was gefunden wird, erscheint hier, bevor etwas geschrieben wird.</translation>
    </message>
    <message>
        <source>...</source>
        <translation>...</translation>
    </message>
    <message>
        <source>Write to</source>
        <translation>Schreiben nach</translation>
    </message>
    <message>
        <source>Add to the open project</source>
        <translation>Zum geöffneten Projekt hinzufügen</translation>
    </message>
    <message>
        <source>Inspect</source>
        <translation>Prüfen</translation>
    </message>
    <message>
        <source>Import</source>
        <translation>Importieren</translation>
    </message>
    <message>
        <source>Recording folder to import</source>
        <translation>Zu importierender Aufnahmeordner</translation>
    </message>
    <message>
        <source>New recording folder</source>
        <translation>Neuer Aufnahmeordner</translation>
    </message>
    <message>
        <source>fx, fy, cx, cy: give four numbers separated by commas, e.g. 525,525,319.5,239.5</source>
        <translation>fx, fy, cx, cy: vier Zahlen mit Kommas getrennt angeben, z. B. 525,525,319.5,239.5</translation>
    </message>
    <message>
        <source>Looking at %1 ...</source>
        <translation>Sehe %1 an ...</translation>
    </message>
    <message>
        <source>Inspecting</source>
        <translation>Prüfe</translation>
    </message>
    <message>
        <source>first frame: %1 % of the depth pixels valid</source>
        <translation>erstes Bild: %1 % der Tiefenpixel gültig</translation>
    </message>
    <message>
        <source>Cannot import this:
%1</source>
        <translation>Das lässt sich nicht importieren:
%1</translation>
    </message>
    <message>
        <source>
Choose where to write the recording.</source>
        <translation>
Wählen Sie, wohin die Aufnahme geschrieben wird.</translation>
    </message>
    <message>
        <source>
%1 exists already: choose a new folder.</source>
        <translation>
%1 gibt es schon: Wählen Sie einen neuen Ordner.</translation>
    </message>
    <message>
        <source>Importing</source>
        <translation>Importiere</translation>
    </message>
    <message>
        <source>
The import stopped, nothing was written:
%1</source>
        <translation>
Der Import wurde abgebrochen, nichts wurde geschrieben:
%1</translation>
    </message>
    <message>
        <source>Confidence files</source>
        <translation>Konfidenzdateien</translation>
    </message>
    <message>
        <source>e.g. confidence/*.png, for ToF cameras that write one</source>
        <translation>z. B. confidence/*.png, für ToF-Kameras, die eine schreiben</translation>
    </message>
    <message>
        <source>Depth is distance along each pixel&apos;s ray (SwissRanger, pmd), not z</source>
        <translation>Tiefe ist die Entfernung entlang des Sehstrahls jedes Pixels (SwissRanger, pmd), nicht z</translation>
    </message>
    <message>
        <source>Folder of a recording (TUM, image folders, Azure Kinect, NYU, SUN, ...), a PCD file or an Azure Kinect .mkv</source>
        <translation>Ordner einer Aufnahme (TUM, Bildordner, Azure Kinect, NYU, SUN, ...), eine PCD-Datei oder eine Azure-Kinect-.mkv</translation>
    </message>
    <message>
        <source>File...</source>
        <translation>Datei...</translation>
    </message>
    <message>
        <source>Recording file to import</source>
        <translation>Zu importierende Aufnahmedatei</translation>
    </message>
    <message>
        <source>Recordings (*.mkv *.pcd);;Azure Kinect recordings (*.mkv);;PCD clouds (*.pcd)</source>
        <translation>Aufnahmen (*.mkv *.pcd);;Azure-Kinect-Aufnahmen (*.mkv);;PCD-Punktwolken (*.pcd)</translation>
    </message>
    <message>
        <source>SUN RGB-D millimetres, bits rotated by 3</source>
        <translation>SUN-RGB-D-Millimeter, Bits um 3 rotiert</translation>
    </message>
    <message>
        <source>NYU raw Kinect disparity, metres = 351.3 / (1092.5 - value)</source>
        <translation>NYU-Kinect-Rohdisparität, Meter = 351,3 / (1092,5 - Wert)</translation>
    </message>
    <message>
        <source>millimetres</source>
        <translation>Millimeter</translation>
    </message>
    <message>
        <source>1/5000 m (TUM)</source>
        <translation>1/5000 m (TUM)</translation>
    </message>
    <message>
        <source>%1 m per unit</source>
        <translation>%1 m je Einheit</translation>
    </message>
    <message>
        <source>format:</source>
        <translation>Format:</translation>
    </message>
    <message>
        <source>source:</source>
        <translation>Quelle:</translation>
    </message>
    <message>
        <source>frames:</source>
        <translation>Bilder:</translation>
    </message>
    <message>
        <source>, metres (OpenEXR float)</source>
        <translation>, Meter (OpenEXR-Gleitkomma)</translation>
    </message>
    <message>
        <source>, %1 if integer, metres if float</source>
        <translation>, %1 bei Ganzzahlen, Meter bei Gleitkomma</translation>
    </message>
    <message>
        <source>depth:</source>
        <translation>Tiefe:</translation>
    </message>
    <message>
        <source>intrinsics:</source>
        <translation>Intrinsik:</translation>
    </message>
    <message>
        <source>fx %1  fy %2  cx %3  cy %4</source>
        <translation>fx %1  fy %2  cx %3  cy %4</translation>
    </message>
    <message>
        <source>  (with distortion)</source>
        <translation>  (mit Verzeichnung)</translation>
    </message>
    <message>
        <source>distances along each pixel&apos;s ray, converted to z</source>
        <translation>Abstände entlang des Sehstrahls jedes Pixels, in z umgerechnet</translation>
    </message>
    <message>
        <source>amplitude:</source>
        <translation>Amplitude:</translation>
    </message>
    <message>
        <source>yes</source>
        <translation>ja</translation>
    </message>
    <message>
        <source>none</source>
        <translation>keine</translation>
    </message>
    <message>
        <source>, confidence: yes</source>
        <translation>, Konfidenz: ja</translation>
    </message>
    <message>
        <source>colour:</source>
        <translation>Farbe:</translation>
    </message>
    <message>
        <source>registered to depth</source>
        <translation>auf die Tiefe registriert</translation>
    </message>
    <message>
        <source>own camera, pose from the calibration</source>
        <translation>eigene Kamera, Lage aus der Kalibrierung</translation>
    </message>
    <message>
        <source>labels:</source>
        <translation>Labels:</translation>
    </message>
    <message>
        <source>duration:</source>
        <translation>Dauer:</translation>
    </message>
    <message>
        <source>%1 s</source>
        <translation>%1 s</translation>
    </message>
    <message>
        <source>note:</source>
        <translation>Hinweis:</translation>
    </message>
</context>
<context>
    <name>tof::widgets::LabelPanel</name>
    <message>
        <source>The class painted (keys 1-9)</source>
        <translation>Die gemalte Klasse (Tasten 1-9)</translation>
    </message>
    <message>
        <source>Tool</source>
        <translation>Werkzeug</translation>
    </message>
    <message>
        <source>Brush</source>
        <translation>Pinsel</translation>
    </message>
    <message>
        <source>Paint the chosen class (B)</source>
        <translation>Die gewählte Klasse malen (B)</translation>
    </message>
    <message>
        <source>Eraser</source>
        <translation>Radierer</translation>
    </message>
    <message>
        <source>Remove labels (E)</source>
        <translation>Labels entfernen (E)</translation>
    </message>
    <message>
        <source>Surface fill</source>
        <translation>Flächenfüllung</translation>
    </message>
    <message>
        <source>Fill the surface under the click with the class, up to depth discontinuities (G)</source>
        <translation>Die Fläche unter dem Klick bis zu Tiefensprüngen mit der Klasse füllen (G)</translation>
    </message>
    <message>
        <source> px</source>
        <translation> px</translation>
    </message>
    <message>
        <source>Brush radius in ToF pixels ([ and ] change it)</source>
        <translation>Pinselradius in ToF-Pixeln ([ und ] ändern ihn)</translation>
    </message>
    <message>
        <source>Brush radius</source>
        <translation>Pinselradius</translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source>The fill continues to a neighbour whose 3D point is closer than this</source>
        <translation>Die Füllung geht zu einem Nachbarn weiter, dessen 3D-Punkt näher als dies liegt</translation>
    </message>
    <message>
        <source>Fill tolerance</source>
        <translation>Fülltoleranz</translation>
    </message>
    <message>
        <source>Label opacity</source>
        <translation>Deckkraft der Labels</translation>
    </message>
    <message>
        <source>Show the forest&apos;s prediction</source>
        <translation>Vorhersage des Waldes zeigen</translation>
    </message>
    <message>
        <source>Forest</source>
        <translation>Wald</translation>
    </message>
    <message>
        <source>Which features the trees may use: colour texture on the surface plane (radius in m), the unnormalised image patch, shape (curvature, moment invariants, FPFH)</source>
        <translation>Welche Merkmale die Bäume nutzen dürfen: Farbtextur in der Oberflächenebene (Radius in m), das unnormierte Bildfenster, Form (Krümmung, Momentinvarianten, FPFH)</translation>
    </message>
    <message>
        <source>Features</source>
        <translation>Merkmale</translation>
    </message>
    <message>
        <source>Trees</source>
        <translation>Bäume</translation>
    </message>
    <message>
        <source>More trees: smoother posteriors, slower (the seed: 5)</source>
        <translation>Mehr Bäume: glattere A-posteriori-Verteilungen, langsamer (Vorlage: 5)</translation>
    </message>
    <message>
        <source>Maximum depth</source>
        <translation>Maximale Tiefe</translation>
    </message>
    <message>
        <source>Deeper trees fit finer detail and overfit sooner (the seed: 10)</source>
        <translation>Tiefere Bäume lernen feinere Details und überanpassen früher (Vorlage: 10)</translation>
    </message>
    <message>
        <source>Fraction of the labelled pixels each tree is trained on (the seed: 0.25)</source>
        <translation>Anteil der gelabelten Pixel, auf dem jeder Baum trainiert wird (Vorlage: 0,25)</translation>
    </message>
    <message>
        <source>Pixels per tree</source>
        <translation>Pixel pro Baum</translation>
    </message>
    <message>
        <source>Functions per node</source>
        <translation>Funktionen pro Knoten</translation>
    </message>
    <message>
        <source>Random node functions tried at each split (the seed: 400)</source>
        <translation>Zufällige Knotenfunktionen, die an jeder Teilung probiert werden (Vorlage: 400)</translation>
    </message>
    <message>
        <source>Thresholds per function</source>
        <translation>Schwellen pro Funktion</translation>
    </message>
    <message>
        <source>Random thresholds tried per function (the seed: 5)</source>
        <translation>Zufällige Schwellen pro Funktion (Vorlage: 5)</translation>
    </message>
    <message>
        <source>Function pool</source>
        <translation>Funktionsvorrat</translation>
    </message>
    <message>
        <source>Node functions drawn once and evaluated for every labelled pixel; each node tries some of them</source>
        <translation>Einmal gezogene Knotenfunktionen, für jedes gelabelte Pixel ausgewertet; jeder Knoten probiert einige davon</translation>
    </message>
    <message>
        <source>Pixels per leaf</source>
        <translation>Pixel pro Blatt</translation>
    </message>
    <message>
        <source>A split leaving fewer pixels on a side is not made</source>
        <translation>Eine Teilung, die auf einer Seite weniger Pixel lässt, wird nicht gemacht</translation>
    </message>
    <message>
        <source>Subsampling</source>
        <translation>Unterabtastung</translation>
    </message>
    <message>
        <source>Classify every n-th pixel in each direction (the seed: 2)</source>
        <translation>Jedes n-te Pixel in jeder Richtung klassifizieren (Vorlage: 2)</translation>
    </message>
    <message>
        <source>Train</source>
        <translation>Trainieren</translation>
    </message>
    <message>
        <source>Train a forest on every labelled pixel of this recording and predict the frame shown (T)</source>
        <translation>Einen Wald auf allen gelabelten Pixeln dieser Aufnahme trainieren und das gezeigte Bild vorhersagen (T)</translation>
    </message>
    <message>
        <source>Live</source>
        <translation>Live</translation>
    </message>
    <message>
        <source>Retrain after every stroke, in the background</source>
        <translation>Nach jedem Strich im Hintergrund neu trainieren</translation>
    </message>
    <message>
        <source>Training...</source>
        <translation>Training...</translation>
    </message>
    <message>
        <source>Add...</source>
        <translation>Hinzufügen...</translation>
    </message>
    <message>
        <source>A new class</source>
        <translation>Eine neue Klasse</translation>
    </message>
    <message>
        <source>Rename...</source>
        <translation>Umbenennen...</translation>
    </message>
    <message>
        <source>Rename the chosen class</source>
        <translation>Die gewählte Klasse umbenennen</translation>
    </message>
    <message>
        <source>Colour...</source>
        <translation>Farbe...</translation>
    </message>
    <message>
        <source>Change the chosen class&apos;s colour</source>
        <translation>Die Farbe der gewählten Klasse ändern</translation>
    </message>
    <message>
        <source>Merge/Delete...</source>
        <translation>Zusammenführen/Löschen...</translation>
    </message>
    <message>
        <source>Relabel every pixel of the chosen class as another class, or as unlabelled (delete)</source>
        <translation>Jedes Pixel der gewählten Klasse einer anderen Klasse zuordnen oder als ungelabelt markieren (löschen)</translation>
    </message>
    <message>
        <source>Add Class</source>
        <translation>Klasse hinzufügen</translation>
    </message>
    <message>
        <source>Name:</source>
        <translation>Name:</translation>
    </message>
    <message>
        <source>Rename Class</source>
        <translation>Klasse umbenennen</translation>
    </message>
    <message>
        <source>Class Colour</source>
        <translation>Klassenfarbe</translation>
    </message>
    <message>
        <source>(none: delete the class, its pixels become unlabelled)</source>
        <translation>(keine: Klasse löschen, ihre Pixel werden ungelabelt)</translation>
    </message>
    <message>
        <source>Merge or Delete Class</source>
        <translation>Klasse zusammenführen oder löschen</translation>
    </message>
    <message>
        <source>Relabel every pixel of &apos;%1&apos; as:</source>
        <translation>Jedes Pixel von &apos;%1&apos; umlabeln als:</translation>
    </message>
    <message>
        <source>Model</source>
        <translation>Modell</translation>
    </message>
    <message>
        <source>Every model trained in this project, kept in its models folder: choose one to show its prediction again</source>
        <translation>Jedes in diesem Projekt trainierte Modell, im Ordner models aufbewahrt: eines wählen, um seine Vorhersage wieder zu zeigen</translation>
    </message>
    <message>
        <source>Label next: trained forests rank the recording&apos;s frames here, most uncertain first.</source>
        <translation>Als Nächstes labeln: Trainierte Wälder ordnen hier die Bilder der Aufnahme, die unsichersten zuerst.</translation>
    </message>
    <message>
        <source>Frames where the forest is least sure (mean entropy of its posterior): painting there teaches it most. Double-click or Enter goes to the frame.</source>
        <translation>Bilder, bei denen der Wald am unsichersten ist (mittlere Entropie seiner A-posteriori-Verteilung): Dort zu malen lehrt ihn am meisten. Doppelklick oder Enter springt zum Bild.</translation>
    </message>
    <message>
        <source>Frame %1   %2 bits   %3 % unsure</source>
        <translation>Bild %1   %2 Bit   %3 % unsicher</translation>
    </message>
    <message>
        <source>Most uncertain around pixels %1..%2, %3..%4 (%5 bits)</source>
        <translation>Am unsichersten um die Pixel %1..%2, %3..%4 (%5 Bit)</translation>
    </message>
    <message>
        <source>Label next: %1 of %2 frames ranked, most uncertain first</source>
        <translation>Als Nächstes labeln: %1 von %2 Bildern geordnet, die unsichersten zuerst</translation>
    </message>
    <message>
        <source>Move the chosen class up the list (its id and labels stay)</source>
        <translation>Die gewählte Klasse in der Liste nach oben schieben (ihre Id und Labels bleiben)</translation>
    </message>
    <message>
        <source>Move the chosen class down the list</source>
        <translation>Die gewählte Klasse in der Liste nach unten schieben</translation>
    </message>
    <message>
        <source>Untick to hide this class&apos;s labels and predicted pixels in the overlay</source>
        <translation>Abwählen, um die Labels und vorhergesagten Pixel dieser Klasse in der Überlagerung auszublenden</translation>
    </message>
    <message>
        <source>Polygon</source>
        <translation>Polygon</translation>
    </message>
    <message>
        <source>Click the corners; click the first corner again or press Enter to fill, Esc to cancel (P)</source>
        <translation>Ecken anklicken; erneut auf die erste Ecke klicken oder Eingabe drücken füllt, Esc bricht ab (P)</translation>
    </message>
    <message>
        <source>pixels</source>
        <translation>Pixel</translation>
    </message>
    <message>
        <source>cm on the surface</source>
        <translation>cm auf der Oberfläche</translation>
    </message>
    <message>
        <source>Pixels: the same size in the image at any distance. Centimetres: a ball of that radius around the point under the brush, the same size in the scene near or far, which leaves what lies behind an object&apos;s edge alone</source>
        <translation>Pixel: im Bild bei jeder Entfernung gleich groß. Zentimeter: eine Kugel dieses Radius um den Punkt unter dem Pinsel, in der Szene nah wie fern gleich groß; was hinter der Kante eines Objekts liegt, bleibt unberührt</translation>
    </message>
    <message>
        <source> cm</source>
        <translation> cm</translation>
    </message>
    <message>
        <source>Brush radius in centimetres on the surface ([ and ] change it)</source>
        <translation>Pinselradius in Zentimetern auf der Oberfläche ([ und ] ändern ihn)</translation>
    </message>
    <message>
        <source>How strongly the chosen class is drawn, as a share of the label opacity (a large background class can be drawn faintly while small objects stand out)</source>
        <translation>Wie kräftig die gewählte Klasse gezeichnet wird, als Anteil der Label-Deckkraft (eine große Hintergrundklasse kann blass bleiben, während kleine Objekte hervortreten)</translation>
    </message>
    <message>
        <source>Chosen class</source>
        <translation>Gewählte Klasse</translation>
    </message>
    <message>
        <source>Create a Project for This Recording</source>
        <translation>Projekt für diese Aufnahme anlegen</translation>
    </message>
    <message>
        <source>Makes a project beside the recording, adds the recording to it and opens it, ready to paint</source>
        <translation>Legt neben der Aufnahme ein Projekt an, fügt die Aufnahme hinzu und öffnet es, bereit zum Malen</translation>
    </message>
    <message>
        <source>random (the seed&apos;s)</source>
        <translation>zufällig (wie im Seed-Artikel)</translation>
    </message>
    <message>
        <source>histogram (every bin edge)</source>
        <translation>Histogramm (jede Klassengrenze)</translation>
    </message>
    <message>
        <source>Random: a few random thresholds per function (the seed). Histogram: each function&apos;s values binned at their quantiles and every bin edge scored, as XGBoost and LightGBM do; more accurate on some data, about twice the training time (docs/forest.md)</source>
        <translation>Zufällig: wenige zufällige Schwellen je Funktion (wie im Seed-Artikel). Histogramm: die Werte jeder Funktion in Quantil-Klassen eingeteilt und jede Klassengrenze bewertet, wie XGBoost und LightGBM es tun; auf manchen Daten genauer, etwa doppelte Trainingszeit (docs/forest.md)</translation>
    </message>
    <message>
        <source>Thresholds</source>
        <translation>Schwellen</translation>
    </message>
    <message>
        <source>Histogram bins</source>
        <translation>Histogrammklassen</translation>
    </message>
    <message>
        <source>Quantile bins per function for the histogram search (2..256)</source>
        <translation>Quantil-Klassen je Funktion für die Histogrammsuche (2..256)</translation>
    </message>
    <message>
        <source>fast (surface and FPFH on 1 cm lattices)</source>
        <translation>schnell (Oberfläche und FPFH auf 1-cm-Gittern)</translation>
    </message>
    <message>
        <source>exact (every pixel; seconds a frame)</source>
        <translation>exakt (jedes Pixel; Sekunden pro Bild)</translation>
    </message>
    <message>
        <source>How frames of more than 50,000 pixels (Kinect, RealSense, Azure Kinect) evaluate their geometry: fast keeps the real-frame accuracy within 0.01 at about a tenth of the time; exact is how models before 2026-12-16 did it (docs/forest.md)</source>
        <translation>Wie Bilder mit mehr als 50.000 Pixeln (Kinect, RealSense, Azure Kinect) ihre Geometrie berechnen: schnell hält die Genauigkeit auf echten Bildern innerhalb von 0,01 bei etwa einem Zehntel der Zeit; exakt rechnet wie Modelle vor dem 16.12.2026 (docs/forest.md)</translation>
    </message>
    <message>
        <source>Large frames</source>
        <translation>Große Bilder</translation>
    </message>
    <message>
        <source>from %1</source>
        <translation>aus %1</translation>
    </message>
    <message>
        <source>Explain the pixel under the cursor</source>
        <translation>Das Pixel unter dem Mauszeiger erklären</translation>
    </message>
    <message>
        <source>Show, for the pixel under the cursor, the node functions each tree tested, their values and thresholds, and the leaf it ended in</source>
        <translation>Für das Pixel unter dem Mauszeiger zeigen, welche Knotenfunktionen jeder Baum geprüft hat, ihre Werte und Schwellen und in welchem Blatt er endete</translation>
    </message>
    <message>
        <source>Hover over the 2D view with a forest&apos;s prediction shown.</source>
        <translation>Mit der Maus über die 2D-Ansicht fahren, während die Vorhersage eines Walds gezeigt wird.</translation>
    </message>
</context>
<context>
    <name>tof::widgets::ModelInfoView</name>
    <message>
        <source>No model: train one or choose one to see which node functions its trees use.</source>
        <translation>Kein Modell: Trainieren oder wählen Sie eines, um zu sehen, welche Knotenfunktionen seine Bäume verwenden.</translation>
    </message>
    <message>
        <source>split nodes</source>
        <translation>Teilungsknoten</translation>
    </message>
    <message>
        <source>Split nodes per depth, by feature group</source>
        <translation>Teilungsknoten je Tiefe, nach Merkmalsgruppe</translation>
    </message>
    <message>
        <source>depth</source>
        <translation>Tiefe</translation>
    </message>
    <message>
        <source>leaves</source>
        <translation>Blätter</translation>
    </message>
    <message>
        <source>Depth at which leaves end</source>
        <translation>Tiefe, in der die Blätter enden</translation>
    </message>
    <message>
        <source>%1 trees (maximum depth %2): %3 split nodes, %4 leaves, the deepest at depth %5. The splits bring %6 bits of information gain per tree (each split&apos;s gain times its share of the tree&apos;s training pixels).</source>
        <translation>%1 Bäume (maximale Tiefe %2): %3 Teilungsknoten, %4 Blätter, das tiefste in Tiefe %5. Die Teilungen bringen %6 Bit Informationsgewinn je Baum (der Gewinn jeder Teilung mal ihrem Anteil an den Trainingspixeln des Baums).</translation>
    </message>
    <message>
        <source>%1 trees (maximum depth %2): %3 split nodes, %4 leaves, the deepest at depth %5. This model was trained before models kept the information gain of a split and the training pixels of a leaf, so the charts count split nodes.</source>
        <translation>%1 Bäume (maximale Tiefe %2): %3 Teilungsknoten, %4 Blätter, das tiefste in Tiefe %5. Dieses Modell wurde trainiert, bevor Modelle den Informationsgewinn einer Teilung und die Trainingspixel eines Blatts speicherten; die Diagramme zählen daher Teilungsknoten.</translation>
    </message>
    <message>
        <source>information gain</source>
        <translation>Informationsgewinn</translation>
    </message>
    <message>
        <source>% of the forest</source>
        <translation>% des Waldes</translation>
    </message>
    <message>
        <source>Split nodes and information gain by channel</source>
        <translation>Teilungsknoten und Informationsgewinn nach Kanal</translation>
    </message>
    <message>
        <source>By node function</source>
        <translation>Nach Knotenfunktion</translation>
    </message>
    <message>
        <source>Training pixels per leaf</source>
        <translation>Trainingspixel je Blatt</translation>
    </message>
    <message>
        <source>Training pixels per leaf: not kept</source>
        <translation>Trainingspixel je Blatt: nicht gespeichert</translation>
    </message>
    <message>
        <source>pixels (from)</source>
        <translation>Pixel (ab)</translation>
    </message>
</context>
<context>
    <name>tof::widgets::NewProjectDialog</name>
    <message>
        <source>New Project</source>
        <translation>Neues Projekt</translation>
    </message>
    <message>
        <source>A new or empty folder</source>
        <translation>Ein neuer oder leerer Ordner</translation>
    </message>
    <message>
        <source>Browse...</source>
        <translation>Durchsuchen...</translation>
    </message>
    <message>
        <source>Folder</source>
        <translation>Ordner</translation>
    </message>
    <message>
        <source>Folder of the new project</source>
        <translation>Ordner des neuen Projekts</translation>
    </message>
    <message>
        <source>Name</source>
        <translation>Name</translation>
    </message>
    <message>
        <source>Background and the seed&apos;s seven categories</source>
        <translation>Hintergrund und die sieben Kategorien des Seed-Artikels</translation>
    </message>
    <message>
        <source>These classes:</source>
        <translation>Diese Klassen:</translation>
    </message>
    <message>
        <source>No classes yet (add them in the Labels panel)</source>
        <translation>Noch keine Klassen (im Label-Bereich hinzufügen)</translation>
    </message>
    <message>
        <source>background, cup, bowl</source>
        <translation>Hintergrund, Tasse, Schüssel</translation>
    </message>
    <message>
        <source>Classes</source>
        <translation>Klassen</translation>
    </message>
    <message>
        <source>Add the recording shown (%1)</source>
        <translation>Die gezeigte Aufnahme hinzufügen (%1)</translation>
    </message>
    <message>
        <source>Create</source>
        <translation>Anlegen</translation>
    </message>
    <message>
        <source>Give the project a name.</source>
        <translation>Geben Sie dem Projekt einen Namen.</translation>
    </message>
</context>
<context>
    <name>tof::widgets::ObjectsPanel</name>
    <message>
        <source> cm</source>
        <translation> cm</translation>
    </message>
    <message>
        <source>object %1</source>
        <translation>Objekt %1</translation>
    </message>
    <message>
        <source>Segmentation</source>
        <translation>Segmentierung</translation>
    </message>
    <message>
        <source>Table plane grid (seed 001)</source>
        <translation>Raster der Tischebene (Seed 001)</translation>
    </message>
    <message>
        <source>Connected depth pixels</source>
        <translation>Zusammenhängende Tiefenpixel</translation>
    </message>
    <message>
        <source>Closest point and tray (seed 002)</source>
        <translation>Nächster Punkt und Tablett (Seed 002)</translation>
    </message>
    <message>
        <source>How the points above the table become objects: connected cells of a grid on the table plane, depth pixels whose 3D points are close, or the nearest depth with a tray distance behind it (watershed on depth)</source>
        <translation>Wie aus den Punkten über dem Tisch Objekte werden: zusammenhängende Zellen eines Rasters auf der Tischebene, Tiefenpixel, deren 3D-Punkte nahe beieinander liegen, oder die nächste Tiefe mit einem Tablettabstand dahinter (Wasserscheide auf der Tiefe)</translation>
    </message>
    <message>
        <source>Objects by</source>
        <translation>Objekte nach</translation>
    </message>
    <message>
        <source>RANSAC</source>
        <translation>RANSAC</translation>
    </message>
    <message>
        <source>3D randomized Hough (seed 001)</source>
        <translation>Randomisierte 3D-Hough-Transformation (Seed 001)</translation>
    </message>
    <message>
        <source>PCL&apos;s RANSAC</source>
        <translation>RANSAC von PCL</translation>
    </message>
    <message>
        <source>How the table plane is found</source>
        <translation>Wie die Tischebene gefunden wird</translation>
    </message>
    <message>
        <source>Table plane</source>
        <translation>Tischebene</translation>
    </message>
    <message>
        <source>Points lower than this above the table belong to it</source>
        <translation>Punkte, die weniger hoch über dem Tisch liegen, gehören zu ihm</translation>
    </message>
    <message>
        <source>Points higher than this above the table are not objects on it</source>
        <translation>Punkte, die höher über dem Tisch liegen, sind keine Objekte darauf</translation>
    </message>
    <message>
        <source>to</source>
        <translation>bis</translation>
    </message>
    <message>
        <source>Height above table</source>
        <translation>Höhe über dem Tisch</translation>
    </message>
    <message>
        <source>Closest point: depths farther than this behind the nearest point are background</source>
        <translation>Nächster Punkt: Tiefen, die weiter als dies hinter dem nächsten Punkt liegen, sind Hintergrund</translation>
    </message>
    <message>
        <source>Tray distance</source>
        <translation>Tablettabstand</translation>
    </message>
    <message>
        <source>Cluster tolerance</source>
        <translation>Cluster-Toleranz</translation>
    </message>
    <message>
        <source>Points closer than this belong to one object: the table grid&apos;s cell, or the largest step between neighbouring depth pixels</source>
        <translation>Punkte, die näher beieinander liegen, gehören zu einem Objekt: die Zelle des Tischrasters oder der größte Sprung zwischen benachbarten Tiefenpixeln</translation>
    </message>
    <message>
        <source>Larger things (the wall behind the table, a window sill) are not objects; 0: no limit</source>
        <translation>Größeres (die Wand hinter dem Tisch, ein Fensterbrett) ist kein Objekt; 0: keine Grenze</translation>
    </message>
    <message>
        <source>no limit</source>
        <translation>keine Grenze</translation>
    </message>
    <message>
        <source>Largest object</source>
        <translation>Größtes Objekt</translation>
    </message>
    <message>
        <source> points</source>
        <translation> Punkte</translation>
    </message>
    <message>
        <source>Smaller clusters are dropped as noise</source>
        <translation>Kleinere Cluster werden als Rauschen verworfen</translation>
    </message>
    <message>
        <source>Smallest object</source>
        <translation>Kleinstes Objekt</translation>
    </message>
    <message>
        <source>Object model</source>
        <translation>Objektmodell</translation>
    </message>
    <message>
        <source>Load Model...</source>
        <translation>Modell laden...</translation>
    </message>
    <message>
        <source>A model from tofcli objects train: its classes name the objects found</source>
        <translation>Ein Modell von tofcli objects train: seine Klassen benennen die gefundenen Objekte</translation>
    </message>
    <message>
        <source>Clear</source>
        <translation>Entfernen</translation>
    </message>
    <message>
        <source>#</source>
        <translation>#</translation>
    </message>
    <message>
        <source>Class</source>
        <translation>Klasse</translation>
    </message>
    <message>
        <source>Confidence</source>
        <translation>Konfidenz</translation>
    </message>
    <message>
        <source>Size</source>
        <translation>Größe</translation>
    </message>
    <message>
        <source>Points</source>
        <translation>Punkte</translation>
    </message>
    <message>
        <source>No model: the objects are found, not named. Load one made by tofcli objects train.</source>
        <translation>Kein Modell: Die Objekte werden gefunden, aber nicht benannt. Laden Sie eines, das tofcli objects train erstellt hat.</translation>
    </message>
    <message>
        <source>object</source>
        <translation>Objekt</translation>
    </message>
    <message>
        <source>maybe several touching</source>
        <translation>vielleicht mehrere, die sich berühren</translation>
    </message>
    <message>
        <source>cut by the image border</source>
        <translation>vom Bildrand abgeschnitten</translation>
    </message>
    <message>
        <source>%1 cm</source>
        <translation>%1 cm</translation>
    </message>
    <message>
        <source>Finding objects...</source>
        <translation>Objekte werden gesucht...</translation>
    </message>
    <message>
        <source>Tracking</source>
        <translation>Verfolgung</translation>
    </message>
    <message>
        <source>Track Recording</source>
        <translation>Aufnahme verfolgen</translation>
    </message>
    <message>
        <source>Follow every object found in the first frame through the whole recording (CamShift on colour and depth), finding lost ones again by segmentation and the model</source>
        <translation>Jedes im ersten Bild gefundene Objekt durch die ganze Aufnahme verfolgen (CamShift auf Farbe und Tiefe); verlorene werden durch Segmentierung und das Modell wiedergefunden</translation>
    </message>
    <message>
        <source>Export Tracks...</source>
        <translation>Spuren exportieren...</translation>
    </message>
    <message>
        <source>Each track&apos;s box, class and 3D pose per frame as CSV or JSON</source>
        <translation>Rahmen, Klasse und 3D-Lage jeder Spur je Bild als CSV oder JSON</translation>
    </message>
    <message>
        <source>Show the tracks on the views and the timeline</source>
        <translation>Die Spuren in den Ansichten und auf der Zeitleiste zeigen</translation>
    </message>
    <message>
        <source>Not tracked yet.</source>
        <translation>Noch nicht verfolgt.</translation>
    </message>
    <message>
        <source>Stop Tracking</source>
        <translation>Verfolgung anhalten</translation>
    </message>
    <message>
        <source>Save Model...</source>
        <translation>Modell speichern...</translation>
    </message>
    <message>
        <source>The model in use (loaded, or learnt from the views collected) as a file for tofcli objects predict and track</source>
        <translation>Das verwendete Modell (geladen oder aus den gesammelten Ansichten gelernt) als Datei für tofcli objects predict und track</translation>
    </message>
    <message>
        <source>Learning</source>
        <translation>Lernen</translation>
    </message>
    <message>
        <source>object name</source>
        <translation>Objektname</translation>
    </message>
    <message>
        <source>What the object is called: a new name, or one the model knows</source>
        <translation>Wie das Objekt heißt: ein neuer Name oder einer, den das Modell kennt</translation>
    </message>
    <message>
        <source>Learn</source>
        <translation>Lernen</translation>
    </message>
    <message>
        <source>Click the object in the 2D view once; its views are then collected as you step through the frames (following it, or by its motion when it is held up), and the model learns after each</source>
        <translation>Klicken Sie das Objekt einmal in der 2D-Ansicht an; seine Ansichten werden dann gesammelt, während Sie durch die Bilder gehen (indem es verfolgt wird oder an seiner Bewegung, wenn es hochgehalten wird), und das Modell lernt nach jeder</translation>
    </message>
    <message>
        <source>The views collected; select one and press Delete (or Reject) to leave it out</source>
        <translation>Die gesammelten Ansichten; wählen Sie eine aus und drücken Sie Entf (oder Verwerfen), um sie wegzulassen</translation>
    </message>
    <message>
        <source>Reject View</source>
        <translation>Ansicht verwerfen</translation>
    </message>
    <message>
        <source>Name an object, press Learn and click it in the 2D view.</source>
        <translation>Benennen Sie ein Objekt, drücken Sie Lernen und klicken Sie es in der 2D-Ansicht an.</translation>
    </message>
</context>
<context>
    <name>tof::widgets::PosteriorBars</name>
    <message>
        <source>The forest&apos;s posterior at the pixel under the cursor: one bar per class</source>
        <translation>Die A-posteriori-Verteilung des Waldes am Pixel unter dem Mauszeiger: ein Balken pro Klasse</translation>
    </message>
    <message>
        <source>Hover a pixel with a prediction to see its posterior</source>
        <translation>Zeigen Sie auf ein Pixel mit Vorhersage, um seine A-posteriori-Verteilung zu sehen</translation>
    </message>
</context>
<context>
    <name>tof::widgets::PreprocessPanel</name>
    <message>
        <source>Amplitude at least</source>
        <translation>Amplitude mindestens</translation>
    </message>
    <message>
        <source>Drop measurements whose returned amplitude is this low: too noisy, or beyond the unambiguous range</source>
        <translation>Messungen mit so geringer Amplitude verwerfen: zu verrauscht oder jenseits des Eindeutigkeitsbereichs</translation>
    </message>
    <message>
        <source>Median filter</source>
        <translation>Medianfilter</translation>
    </message>
    <message>
        <source>Median of the valid depths around each pixel, against noise before jump-edge detection</source>
        <translation>Median der gültigen Tiefen um jedes Pixel, gegen Rauschen vor der Sprungkantenerkennung</translation>
    </message>
    <message>
        <source>3 x 3</source>
        <translation>3 x 3</translation>
    </message>
    <message>
        <source>5 x 5</source>
        <translation>5 x 5</translation>
    </message>
    <message>
        <source>Jump edges below</source>
        <translation>Sprungkanten unter</translation>
    </message>
    <message>
        <source>Remove points that lie almost along the line of sight of a neighbour: the mixed pixels between a foreground and a background surface</source>
        <translation>Punkte entfernen, die fast auf der Sichtlinie eines Nachbarn liegen: die Mischpixel zwischen Vorder- und Hintergrundfläche</translation>
    </message>
    <message>
        <source> deg</source>
        <translation> Grad</translation>
    </message>
    <message>
        <source>Show the preprocessed cloud in 3D</source>
        <translation>Vorverarbeitete Punktwolke in 3D zeigen</translation>
    </message>
    <message>
        <source>&lt;span style=&apos;color:#0040a0&apos;&gt;&amp;#9632;&lt;/span&gt; low amplitude &amp;nbsp; &lt;span style=&apos;color:#ffd700&apos;&gt;&amp;#9632;&lt;/span&gt; jump edge &amp;nbsp; &lt;span style=&apos;color:#ff00ff&apos;&gt;&amp;#9632;&lt;/span&gt; no depth</source>
        <translation>&lt;span style=&apos;color:#0040a0&apos;&gt;&amp;#9632;&lt;/span&gt; geringe Amplitude &amp;nbsp; &lt;span style=&apos;color:#ffd700&apos;&gt;&amp;#9632;&lt;/span&gt; Sprungkante &amp;nbsp; &lt;span style=&apos;color:#ff00ff&apos;&gt;&amp;#9632;&lt;/span&gt; keine Tiefe</translation>
    </message>
    <message>
        <source>Of %1 valid pixels: %2 below the amplitude threshold, %3 jump edges removed.</source>
        <translation>Von %1 gültigen Pixeln: %2 unter der Amplitudenschwelle, %3 Sprungkanten entfernt.</translation>
    </message>
</context>
<context>
    <name>tof::widgets::SweepHeatMap</name>
    <message>
        <source>  (dark %1, bright %2)</source>
        <translation>  (dunkel %1, hell %2)</translation>
    </message>
</context>
<context>
    <name>tof::widgets::SweepPanel</name>
    <message>
        <source>Values separated by commas (5,10,20), or a range of whole numbers: 1-20, or 1-20:5 for every 5th</source>
        <translation>Werte durch Kommas getrennt (5,10,20) oder ein Bereich ganzer Zahlen: 1-20, oder 1-20:5 für jeden fünften</translation>
    </message>
    <message>
        <source>Parameter</source>
        <translation>Parameter</translation>
    </message>
    <message>
        <source>Second parameter</source>
        <translation>Zweiter Parameter</translation>
    </message>
    <message>
        <source>Sweep every pair of values of two parameters: drawn as a heat map</source>
        <translation>Jedes Wertepaar zweier Parameter durchlaufen: als Heatmap gezeichnet</translation>
    </message>
    <message>
        <source>ground-truth frames without painted labels</source>
        <translation>Ground-Truth-Bilder ohne gemalte Labels</translation>
    </message>
    <message>
        <source>every n-th labelled frame</source>
        <translation>jedes n-te gelabelte Bild</translation>
    </message>
    <message>
        <source>The frames each model is evaluated on, never trained on: a project&apos;s ground-truth frames that nobody painted (as Evaluate Models), or every n-th labelled frame held out of training</source>
        <translation>Die Bilder, auf denen jedes Modell bewertet und nie trainiert wird: die Ground-Truth-Bilder des Projekts, die niemand bemalt hat (wie bei Modelle bewerten), oder jedes n-te gelabelte Bild, das vom Training ausgenommen wird</translation>
    </message>
    <message>
        <source>n = </source>
        <translation>n = </translation>
    </message>
    <message>
        <source>Evaluated on</source>
        <translation>Bewertet auf</translation>
    </message>
    <message>
        <source>Run Sweep</source>
        <translation>Durchlauf starten</translation>
    </message>
    <message>
        <source>Train one forest per setting in the background, from the Labels panel&apos;s settings, each kept in the project&apos;s model history, and evaluate each on the held-out frames</source>
        <translation>Im Hintergrund einen Wald je Einstellung trainieren, ausgehend von den Einstellungen der Label-Leiste, jeden im Modellverlauf des Projekts behalten und jeden auf den zurückgehaltenen Bildern bewerten</translation>
    </message>
    <message>
        <source>Stop</source>
        <translation>Anhalten</translation>
    </message>
    <message>
        <source>Stop after the setting being trained: the finished ones stay, no half-trained model is kept</source>
        <translation>Nach der Einstellung anhalten, die gerade trainiert wird: die fertigen bleiben, kein halb trainiertes Modell wird behalten</translation>
    </message>
    <message>
        <source>Hold Out Every 3rd Frame</source>
        <translation>Jedes 3. Bild zurückhalten</translation>
    </message>
    <message>
        <source>Every 3rd labelled frame is held out of training and evaluated on: Run Sweep again.</source>
        <translation>Jedes 3. gelabelte Bild wird vom Training ausgenommen und zur Bewertung genutzt: Durchlauf erneut starten.</translation>
    </message>
    <message>
        <source>Stopping after the setting being trained...</source>
        <translation>Halte nach der Einstellung an, die gerade trainiert wird …</translation>
    </message>
    <message>
        <source>Without background</source>
        <translation>Ohne Hintergrund</translation>
    </message>
    <message>
        <source>Accuracy and mean IoU over the classes other than background</source>
        <translation>Genauigkeit und mittlere IoU über die Klassen außer Hintergrund</translation>
    </message>
    <message>
        <source>class average</source>
        <translation>Klassenmittel</translation>
    </message>
    <message>
        <source>global accuracy</source>
        <translation>globale Genauigkeit</translation>
    </message>
    <message>
        <source>mean IoU</source>
        <translation>mittlere IoU</translation>
    </message>
    <message>
        <source>training s</source>
        <translation>Training s</translation>
    </message>
    <message>
        <source>prediction ms per frame</source>
        <translation>Vorhersage ms pro Bild</translation>
    </message>
    <message>
        <source>What the heat map of two parameters shows</source>
        <translation>Was die Heatmap zweier Parameter zeigt</translation>
    </message>
    <message>
        <source>Heat map:</source>
        <translation>Heatmap:</translation>
    </message>
    <message>
        <source>Show in Evaluate Models</source>
        <translation>In Modelle bewerten zeigen</translation>
    </message>
    <message>
        <source>Evaluate the chosen point&apos;s model beside the model shown now</source>
        <translation>Das Modell des gewählten Punkts neben dem gerade gezeigten Modell bewerten</translation>
    </message>
    <message>
        <source>%1: class average %2, global %3, mean IoU %4; trained in %5 s</source>
        <translation>%1: Klassenmittel %2, global %3, mittlere IoU %4; trainiert in %5 s</translation>
    </message>
    <message>
        <source>Models of a sweep on a recording are not kept: open a project to keep them</source>
        <translation>Modelle eines Durchlaufs auf einer Aufnahme werden nicht behalten: ein Projekt öffnen, um sie zu behalten</translation>
    </message>
    <message>
        <source> without background</source>
        <translation> ohne Hintergrund</translation>
    </message>
    <message>
        <source>Accuracy on the held-out frames</source>
        <translation>Genauigkeit auf den zurückgehaltenen Bildern</translation>
    </message>
    <message>
        <source>Time</source>
        <translation>Zeit</translation>
    </message>
    <message>
        <source>accuracy</source>
        <translation>Genauigkeit</translation>
    </message>
    <message>
        <source>global</source>
        <translation>global</translation>
    </message>
    <message>
        <source>chosen</source>
        <translation>gewählt</translation>
    </message>
    <message>
        <source>prediction ms</source>
        <translation>Vorhersage ms</translation>
    </message>
    <message>
        <source>class avg</source>
        <translation>Klassenmittel</translation>
    </message>
    <message>
        <source>class avg w/o bg</source>
        <translation>Klassenmittel o. Hg.</translation>
    </message>
    <message>
        <source>global w/o bg</source>
        <translation>global o. Hg.</translation>
    </message>
    <message>
        <source>train s</source>
        <translation>Training s</translation>
    </message>
    <message>
        <source>predict ms</source>
        <translation>Vorhersage ms</translation>
    </message>
    <message>
        <source>model</source>
        <translation>Modell</translation>
    </message>
    <message>
        <source>not kept</source>
        <translation>nicht behalten</translation>
    </message>
    <message>
        <source>Time, a colour per %1 (solid: training, dashed: prediction)</source>
        <translation>Zeit, eine Farbe je %1 (durchgezogen: Training, gestrichelt: Vorhersage)</translation>
    </message>
    <message>
        <source>Click a point to train with its setting: the Labels panel takes it, and Evaluate Models its model.</source>
        <translation>Einen Punkt anklicken, um mit seiner Einstellung zu trainieren: die Label-Leiste übernimmt sie und Modelle bewerten sein Modell.</translation>
    </message>
</context>
<context>
    <name>tof::widgets::TaskRunner</name>
    <message>
        <source>Another job is still running; wait for it or cancel it.</source>
        <translation>Eine andere Aufgabe läuft noch; warten Sie oder brechen Sie sie ab.</translation>
    </message>
    <message>
        <source>Cancelled; nothing was changed.</source>
        <translation>Abgebrochen; nichts wurde verändert.</translation>
    </message>
</context>
<context>
    <name>tof::widgets::TaskScheduler</name>
    <message>
        <source>The data changed while the job ran; its result was dropped.</source>
        <translation>Die Daten haben sich während der Arbeit geändert; ihr Ergebnis wurde verworfen.</translation>
    </message>
</context>
<context>
    <name>tof::widgets::TimelineStrip</name>
    <message>
        <source>Timeline: click or drag to move through the recording</source>
        <translation>Zeitleiste: Klicken oder ziehen, um sich durch die Aufnahme zu bewegen</translation>
    </message>
    <message>
        <source>No recording</source>
        <translation>Keine Aufnahme</translation>
    </message>
</context>
<context>
    <name>tof::workbench::AboutReaction</name>
    <message>
        <source>built with</source>
        <translation>gebaut mit</translation>
    </message>
    <message>
        <source>built with; tofcli&apos;s reference module</source>
        <translation>gebaut mit; Referenzmodul von tofcli</translation>
    </message>
    <message>
        <source>&lt;h3&gt;ToF Workbench %1&lt;/h3&gt;&lt;p&gt;Label Time-of-Flight and colour recordings, calibrate the rig and train per-pixel random forests.&lt;/p&gt;&lt;p&gt;Build commit %2&lt;/p&gt;</source>
        <translation>&lt;h3&gt;ToF Workbench %1&lt;/h3&gt;&lt;p&gt;Time-of-Flight- und Farbaufnahmen beschriften, das Kamerasystem kalibrieren und pixelweise Random Forests trainieren.&lt;/p&gt;&lt;p&gt;Build-Commit %2&lt;/p&gt;</translation>
    </message>
    <message>
        <source>Library</source>
        <translation>Bibliothek</translation>
    </message>
    <message>
        <source>Version</source>
        <translation>Version</translation>
    </message>
    <message>
        <source>Licence</source>
        <translation>Lizenz</translation>
    </message>
    <message>
        <source>About ToF Workbench</source>
        <translation>Über ToF Workbench</translation>
    </message>
    <message>
        <source>&lt;p&gt;Licence: %1 (share/doc/tofworkbench/copyright)&lt;/p&gt;</source>
        <translation>&lt;p&gt;Lizenz: %1 (share/doc/tofworkbench/copyright)&lt;/p&gt;</translation>
    </message>
</context>
<context>
    <name>tof::workbench::AddRecordingReaction</name>
    <message>
        <source>Add Recording to Project</source>
        <translation>Aufnahme zum Projekt hinzufügen</translation>
    </message>
</context>
<context>
    <name>tof::workbench::CompareObjectClassifiersReaction</name>
    <message>
        <source>Compare Object Classifiers is running: click to show it</source>
        <translation>Der Vergleich der Objektklassifikatoren läuft: zum Anzeigen klicken</translation>
    </message>
    <message>
        <source>Compare Object Classifiers: %1</source>
        <translation>Objektklassifikatoren vergleichen: %1</translation>
    </message>
    <message>
        <source>Compare Object Classifiers stopped: %1</source>
        <translation>Vergleich der Objektklassifikatoren abgebrochen: %1</translation>
    </message>
    <message>
        <source>cancelled</source>
        <translation>abgebrochen</translation>
    </message>
    <message>
        <source>Classifiers compared: %1</source>
        <translation>Klassifikatoren verglichen: %1</translation>
    </message>
    <message>
        <source>Reliability over the recording: %1</source>
        <translation>Zuverlässigkeit über die Aufnahme: %1</translation>
    </message>
</context>
<context>
    <name>tof::workbench::DemoReaction</name>
    <message>
        <source>Preparing the demo project</source>
        <translation>Demoprojekt wird vorbereitet</translation>
    </message>
    <message>
        <source>Demo project</source>
        <translation>Demoprojekt</translation>
    </message>
</context>
<context>
    <name>tof::workbench::EvaluationTabs</name>
    <message>
        <source>Two Models</source>
        <translation>Zwei Modelle</translation>
    </message>
    <message>
        <source>What the Forest Uses</source>
        <translation>Was der Wald nutzt</translation>
    </message>
    <message>
        <source>Sweep</source>
        <translation>Durchlauf</translation>
    </message>
</context>
<context>
    <name>tof::workbench::ExportDescriptorTableReaction</name>
    <message>
        <source>Labelled Object Views to Describe</source>
        <translation>Zu beschreibende gelabelte Objektansichten</translation>
    </message>
    <message>
        <source>Export Descriptor Table</source>
        <translation>Deskriptortabelle exportieren</translation>
    </message>
    <message>
        <source>ARFF for Weka (*.arff);;CSV (*.csv)</source>
        <translation>ARFF für Weka (*.arff);;CSV (*.csv)</translation>
    </message>
    <message>
        <source>Export descriptor table</source>
        <translation>Deskriptortabelle exportieren</translation>
    </message>
    <message>
        <source>%1: the table is written as ARFF (.arff) or CSV (.csv); give one of those endings.</source>
        <translation>%1: die Tabelle wird als ARFF (.arff) oder CSV (.csv) geschrieben; eine dieser Endungen angeben.</translation>
    </message>
    <message>
        <source>%1: no such folder of labelled object views.</source>
        <translation>%1: kein solcher Ordner gelabelter Objektansichten.</translation>
    </message>
    <message>
        <source>Describing object views</source>
        <translation>Objektansichten werden beschrieben</translation>
    </message>
    <message numerus="yes">
        <source>Wrote %n object view(s) (%1 classes, %2 instances, %3 columns) to %4</source>
        <translation>
            <numerusform>%n Objektansicht (%1 Klassen, %2 Instanzen, %3 Spalten) nach %4 geschrieben</numerusform>
            <numerusform>%n Objektansichten (%1 Klassen, %2 Instanzen, %3 Spalten) nach %4 geschrieben</numerusform>
        </translation>
    </message>
</context>
<context>
    <name>tof::workbench::ExportFrameCloudReaction</name>
    <message>
        <source>Export Frame Cloud</source>
        <translation>Punktwolke des Bildes exportieren</translation>
    </message>
    <message>
        <source>Point clouds (*.ply *.pcd)</source>
        <translation>Punktwolken (*.ply *.pcd)</translation>
    </message>
    <message>
        <source>Wrote %1 (%2 points)</source>
        <translation>%1 geschrieben (%2 Punkte)</translation>
    </message>
    <message>
        <source>Export frame cloud</source>
        <translation>Punktwolke exportieren</translation>
    </message>
</context>
<context>
    <name>tof::workbench::ExportLabelsReaction</name>
    <message>
        <source>Export Labels (a new folder)</source>
        <translation>Labels exportieren (ein neuer Ordner)</translation>
    </message>
    <message>
        <source>Open a project: labels are painted into projects.</source>
        <translation>Öffnen Sie ein Projekt: Labels werden in Projekte gemalt.</translation>
    </message>
    <message>
        <source>Export labels</source>
        <translation>Labels exportieren</translation>
    </message>
    <message>
        <source>Exporting labels</source>
        <translation>Exportiere Labels</translation>
    </message>
    <message numerus="yes">
        <source>Wrote the labels of %n frame(s) to %1</source>
        <translation>
            <numerusform>Die Labels von %n Bild nach %1 geschrieben</numerusform>
            <numerusform>Die Labels von %n Bildern nach %1 geschrieben</numerusform>
        </translation>
    </message>
    <message>
        <source>busy</source>
        <translation>beschäftigt</translation>
    </message>
</context>
<context>
    <name>tof::workbench::ExportModelReaction</name>
    <message>
        <source>Export Model</source>
        <translation>Modell exportieren</translation>
    </message>
    <message>
        <source>ToF Workbench models (*.tofforest)</source>
        <translation>ToF-Workbench-Modelle (*.tofforest)</translation>
    </message>
    <message>
        <source>Export model</source>
        <translation>Modell exportieren</translation>
    </message>
    <message>
        <source>Train a forest first (Labels and Forest panel).</source>
        <translation>Erst einen Wald trainieren (Bereich Labels und Wald).</translation>
    </message>
    <message>
        <source>Wrote %1 and its model card</source>
        <translation>%1 und seine Modellkarte geschrieben</translation>
    </message>
</context>
<context>
    <name>tof::workbench::ExportObjectCropsReaction</name>
    <message>
        <source>Export Object Crops (a new folder)</source>
        <translation>Objektausschnitte exportieren (ein neuer Ordner)</translation>
    </message>
    <message>
        <source>Open a recording first: its objects are exported.</source>
        <translation>Zuerst eine Aufnahme öffnen: ihre Objekte werden exportiert.</translation>
    </message>
    <message>
        <source>Export object crops</source>
        <translation>Objektausschnitte exportieren</translation>
    </message>
    <message>
        <source>Exporting object crops</source>
        <translation>Objektausschnitte werden exportiert</translation>
    </message>
    <message numerus="yes">
        <source>Wrote %n object crop(s) of %1 frame(s) in %2 class folder(s) to %3</source>
        <translation>
            <numerusform>%n Objektausschnitt aus %1 Bild(ern) in %2 Klassenordner(n) nach %3 geschrieben</numerusform>
            <numerusform>%n Objektausschnitte aus %1 Bild(ern) in %2 Klassenordner(n) nach %3 geschrieben</numerusform>
        </translation>
    </message>
    <message>
        <source>(no object model: one folder &apos;object&apos;)</source>
        <translation>(kein Objektmodell: ein Ordner „object“)</translation>
    </message>
    <message numerus="yes">
        <source>%n object(s) without a colour crop left out</source>
        <translation>
            <numerusform>%n Objekt ohne Farbausschnitt ausgelassen</numerusform>
            <numerusform>%n Objekte ohne Farbausschnitt ausgelassen</numerusform>
        </translation>
    </message>
</context>
<context>
    <name>tof::workbench::ExportPredictionsReaction</name>
    <message>
        <source>Export Predictions (a new folder)</source>
        <translation>Vorhersagen exportieren (ein neuer Ordner)</translation>
    </message>
    <message>
        <source>Train a forest first (Labels and Forest panel).</source>
        <translation>Erst einen Wald trainieren (Bereich Labels und Wald).</translation>
    </message>
    <message>
        <source>Export predictions</source>
        <translation>Vorhersagen exportieren</translation>
    </message>
    <message>
        <source>Exporting predictions</source>
        <translation>Exportiere Vorhersagen</translation>
    </message>
    <message numerus="yes">
        <source>Wrote the predictions of %n frame(s) to %1</source>
        <translation>
            <numerusform>Die Vorhersage von %n Bild nach %1 geschrieben</numerusform>
            <numerusform>Die Vorhersagen von %n Bildern nach %1 geschrieben</numerusform>
        </translation>
    </message>
</context>
<context>
    <name>tof::workbench::ExportTracksReaction</name>
    <message>
        <source>Export Tracks</source>
        <translation>Spuren exportieren</translation>
    </message>
    <message>
        <source>CSV (*.csv);;JSON (*.json)</source>
        <translation>CSV (*.csv);;JSON (*.json)</translation>
    </message>
</context>
<context>
    <name>tof::workbench::FrameDisplay</name>
    <message>
        <source>Depth</source>
        <translation>Tiefe</translation>
    </message>
    <message>
        <source>Amplitude</source>
        <translation>Amplitude</translation>
    </message>
    <message>
        <source>Ground truth</source>
        <translation>Referenzlabels</translation>
    </message>
    <message>
        <source>Forest uncertainty</source>
        <translation>Unsicherheit des Waldes</translation>
    </message>
    <message>
        <source>Which stream the 2D view shows</source>
        <translation>Welchen Datenstrom die 2D-Ansicht zeigt</translation>
    </message>
    <message>
        <source>Show </source>
        <translation>Zeige </translation>
    </message>
    <message>
        <source>Auto window</source>
        <translation>Auto-Fenster</translation>
    </message>
    <message>
        <source>Window depth and amplitude to the 1st..99th percentile of each frame</source>
        <translation>Tiefe und Amplitude auf das 1.–99. Perzentil jedes Bildes fenstern</translation>
    </message>
    <message>
        <source>Value shown at the bottom of the colour scale (depth in metres)</source>
        <translation>Wert am unteren Ende der Farbskala (Tiefe in Metern)</translation>
    </message>
    <message>
        <source>Value shown at the top of the colour scale (depth in metres)</source>
        <translation>Wert am oberen Ende der Farbskala (Tiefe in Metern)</translation>
    </message>
    <message>
        <source>Depth edges</source>
        <translation>Tiefenkanten</translation>
    </message>
    <message>
        <source>Draw the depth image&apos;s edges on the colour image: with a good calibration they follow the outlines</source>
        <translation>Die Kanten des Tiefenbilds auf das Farbbild zeichnen: bei guter Kalibrierung folgen sie den Umrissen</translation>
    </message>
    <message>
        <source>Blend the registered colour (right) with the depth picture (left)</source>
        <translation>Die registrierte Farbe (rechts) mit dem Tiefenbild (links) überblenden</translation>
    </message>
    <message>
        <source>Colour</source>
        <translation>Farbe</translation>
    </message>
    <message>
        <source>Forest prediction</source>
        <translation>Vorhersage des Waldes</translation>
    </message>
    <message>
        <source>How the 3D view colours its points</source>
        <translation>Wie die 3D-Ansicht ihre Punkte einfärbt</translation>
    </message>
    <message>
        <source>Colour by </source>
        <translation>Färben nach </translation>
    </message>
    <message>
        <source>Paint</source>
        <translation>Malen</translation>
    </message>
    <message>
        <source>Paint labels on the points with the left button, with the tool and class of the Labels panel (Ctrl+left still turns the view); needs the Labels panel open</source>
        <translation>Mit der linken Taste Labels auf die Punkte malen, mit Werkzeug und Klasse der Label-Leiste (Strg+links dreht die Ansicht weiterhin); die Label-Leiste muss offen sein</translation>
    </message>
    <message>
        <source>Reset view</source>
        <translation>Ansicht zurücksetzen</translation>
    </message>
    <message>
        <source>Look from the ToF camera (R)</source>
        <translation>Aus Sicht der ToF-Kamera (R)</translation>
    </message>
    <message>
        <source>Preprocessing: %1</source>
        <translation>Vorverarbeitung: %1</translation>
    </message>
    <message>
        <source>Registering colour</source>
        <translation>Farbe wird registriert</translation>
    </message>
    <message>
        <source>The colour of this frame cannot be registered: %1</source>
        <translation>Die Farbe dieses Bildes lässt sich nicht registrieren: %1</translation>
    </message>
    <message>
        <source>The forest does not know the class chosen in the Labels panel</source>
        <translation>Der Wald kennt die im Bereich Labels gewählte Klasse nicht</translation>
    </message>
    <message>
        <source>This recording has no such stream</source>
        <translation>Diese Aufnahme hat keinen solchen Datenstrom</translation>
    </message>
    <message>
        <source>colour pixel (%1, %2)  RGB %3 %4 %5</source>
        <translation>Farbpixel (%1, %2)  RGB %3 %4 %5</translation>
    </message>
    <message>
        <source>  shows ToF pixel (%1, %2) at %3 m</source>
        <translation>  zeigt ToF-Pixel (%1, %2) in %3 m</translation>
    </message>
    <message>
        <source>  labelled %1</source>
        <translation>  gelabelt als %1</translation>
    </message>
    <message>
        <source>pixel (%1, %2)</source>
        <translation>Pixel (%1, %2)</translation>
    </message>
    <message>
        <source>pixel (%1, %2)  amplitude %3</source>
        <translation>Pixel (%1, %2)  Amplitude %3</translation>
    </message>
    <message>
        <source>  depth %1 m  point (%2, %3, %4) m</source>
        <translation>  Tiefe %1 m  Punkt (%2, %3, %4) m</translation>
    </message>
    <message>
        <source>  depth invalid</source>
        <translation>  Tiefe ungültig</translation>
    </message>
    <message>
        <source>  forest: %1 (entropy %2 bits)</source>
        <translation>  Wald: %1 (Entropie %2 Bit)</translation>
    </message>
    <message>
        <source>  removed: low amplitude</source>
        <translation>  entfernt: geringe Amplitude</translation>
    </message>
    <message>
        <source>  removed: jump edge</source>
        <translation>  entfernt: Sprungkante</translation>
    </message>
    <message>
        <source>  class %1</source>
        <translation>  Klasse %1</translation>
    </message>
    <message>
        <source>track %1</source>
        <translation>Spur %1</translation>
    </message>
    <message>
        <source>#%1 %2</source>
        <translation>#%1 %2</translation>
    </message>
    <message>
        <source>%1 (lost)</source>
        <translation>%1 (verloren)</translation>
    </message>
    <message>
        <source>%1 (found)</source>
        <translation>%1 (wiedergefunden)</translation>
    </message>
</context>
<context>
    <name>tof::workbench::LabellingController</name>
    <message>
        <source>Labels of this frame cannot be read (%1); painting is off so nothing overwrites them</source>
        <translation>Die Labels dieses Bildes sind nicht lesbar (%1); Malen ist aus, damit nichts sie überschreibt</translation>
    </message>
    <message>
        <source>The labels of this frame cannot be read; see the status bar.</source>
        <translation>Die Labels dieses Bildes sind nicht lesbar; siehe Statusleiste.</translation>
    </message>
    <message>
        <source>Add a recording to the project to paint on it (File &gt; Add Recording to Project).</source>
        <translation>Fügen Sie dem Projekt eine Aufnahme hinzu, um darauf zu malen (Datei &gt; Aufnahme zum Projekt hinzufügen).</translation>
    </message>
    <message>
        <source>Labels belong to a project: make one for this recording (one click below), open a project, or File &gt; New Project.</source>
        <translation>Labels gehören zu einem Projekt: legen Sie eines für diese Aufnahme an (ein Klick unten), öffnen Sie ein Projekt, oder Datei &gt; Neues Projekt.</translation>
    </message>
    <message>
        <source>The polygon tool draws in the 2D view; in 3D use the brush, eraser or fill</source>
        <translation>Das Polygon-Werkzeug zeichnet in der 2D-Ansicht; in 3D Pinsel, Radierer oder Füllen verwenden</translation>
    </message>
    <message>
        <source>Choose a class to paint first</source>
        <translation>Erst eine Klasse zum Malen wählen</translation>
    </message>
    <message numerus="yes">
        <source>Polygon: %n corner(s); click the first corner or press Enter to fill, Esc to cancel</source>
        <translation>
            <numerusform>Polygon: %n Ecke; erste Ecke anklicken oder Eingabe drücken füllt, Esc bricht ab</numerusform>
            <numerusform>Polygon: %n Ecken; erste Ecke anklicken oder Eingabe drücken füllt, Esc bricht ab</numerusform>
        </translation>
    </message>
    <message>
        <source>Nothing to fill here (no depth, or already this class)</source>
        <translation>Hier gibt es nichts zu füllen (keine Tiefe oder schon diese Klasse)</translation>
    </message>
    <message>
        <source>A polygon needs at least three corners</source>
        <translation>Ein Polygon braucht mindestens drei Ecken</translation>
    </message>
    <message>
        <source>The polygon holds no pixel of another class</source>
        <translation>Das Polygon enthält kein Pixel einer anderen Klasse</translation>
    </message>
    <message numerus="yes">
        <source>Erase %n pixel(s)</source>
        <translation>
            <numerusform>%n Pixel radieren</numerusform>
            <numerusform>%n Pixel radieren</numerusform>
        </translation>
    </message>
    <message numerus="yes">
        <source>Label %n pixel(s)</source>
        <translation>
            <numerusform>%n Pixel labeln</numerusform>
            <numerusform>%n Pixel labeln</numerusform>
        </translation>
    </message>
    <message>
        <source>Labels not saved: %1</source>
        <translation>Labels nicht gespeichert: %1</translation>
    </message>
    <message>
        <source>Changed the labels of frame %1</source>
        <translation>Labels von Bild %1 geändert</translation>
    </message>
    <message>
        <source>Undo failed: %1</source>
        <translation>Rückgängig fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>Undo failed: the recording is no longer in the project</source>
        <translation>Rückgängig fehlgeschlagen: Die Aufnahme gehört nicht mehr zum Projekt</translation>
    </message>
    <message>
        <source>Classes not saved: %1</source>
        <translation>Klassen nicht gespeichert: %1</translation>
    </message>
    <message>
        <source>Classes</source>
        <translation>Klassen</translation>
    </message>
    <message>
        <source>Add class</source>
        <translation>Klasse hinzufügen</translation>
    </message>
    <message>
        <source>Add class %1</source>
        <translation>Klasse %1 hinzufügen</translation>
    </message>
    <message>
        <source>Rename class</source>
        <translation>Klasse umbenennen</translation>
    </message>
    <message>
        <source>Rename class to %1</source>
        <translation>Klasse in %1 umbenennen</translation>
    </message>
    <message>
        <source>Class colour</source>
        <translation>Klassenfarbe</translation>
    </message>
    <message>
        <source>Recolour class</source>
        <translation>Klasse umfärben</translation>
    </message>
    <message>
        <source>Move class</source>
        <translation>Klasse verschieben</translation>
    </message>
    <message>
        <source>Merge classes</source>
        <translation>Klassen zusammenführen</translation>
    </message>
    <message>
        <source>Choose two different classes of the project.</source>
        <translation>Zwei verschiedene Klassen des Projekts wählen.</translation>
    </message>
    <message>
        <source>Delete class %1</source>
        <translation>Klasse %1 löschen</translation>
    </message>
    <message>
        <source>Merge class %1</source>
        <translation>Klasse %1 zusammenführen</translation>
    </message>
    <message>
        <source>A class edit is still being written to the label files; try again in a moment.</source>
        <translation>Eine Klassenänderung wird noch in die Label-Dateien geschrieben; bitte gleich noch einmal versuchen.</translation>
    </message>
    <message>
        <source>Some of the label journal could not be applied (%1); it is kept as %2.</source>
        <translation>Ein Teil des Label-Journals ließ sich nicht anwenden (%1); es bleibt als %2 erhalten.</translation>
    </message>
    <message>
        <source>The label journal could not be applied: %1. It is kept as it was; the labels on disk are unchanged.</source>
        <translation>Das Label-Journal ließ sich nicht anwenden: %1. Es bleibt, wie es war; die gespeicherten Labels sind unverändert.</translation>
    </message>
    <message>
        <source>Crash-safe labelling is off: %1. Labels are still saved after each stroke.</source>
        <translation>Absturzsicheres Labeln ist aus: %1. Labels werden weiter nach jedem Strich gespeichert.</translation>
    </message>
    <message numerus="yes">
        <source>frame(s) %1 of %2</source>
        <translation>
            <numerusform>Bild %1 von %2</numerusform>
            <numerusform>Bilder %1 von %2</numerusform>
        </translation>
    </message>
    <message numerus="yes">
        <source>Recovered painting that was not saved when the workbench stopped: %n edit(s) on %1. It is saved now.</source>
        <translation>
            <numerusform>Wiederhergestellt, was beim Beenden der Workbench nicht gespeichert war: %n Bearbeitung auf %1. Sie ist jetzt gespeichert.</numerusform>
            <numerusform>Wiederhergestellt, was beim Beenden der Workbench nicht gespeichert war: %n Bearbeitungen auf %1. Sie sind jetzt gespeichert.</numerusform>
        </translation>
    </message>
    <message>
        <source>This project&apos;s folder cannot be written (%1): nothing painted could be saved. File &gt; Save Project As makes a copy you can paint in.</source>
        <translation>Der Ordner dieses Projekts ist nicht beschreibbar (%1): Gemaltes könnte nicht gespeichert werden. Datei &gt; Projekt speichern unter legt eine Kopie an, in der Sie malen können.</translation>
    </message>
    <message>
        <source>The label files are being rewritten (a class edit, or a copy of the project); painting is back when that is done.</source>
        <translation>Die Label-Dateien werden gerade neu geschrieben (eine Klassenänderung oder eine Kopie des Projekts); danach kann wieder gemalt werden.</translation>
    </message>
</context>
<context>
    <name>tof::workbench::LoadObjectModelReaction</name>
    <message>
        <source>Load Object Model</source>
        <translation>Objektmodell laden</translation>
    </message>
    <message>
        <source>Object models (*.json);;All files (*)</source>
        <translation>Objektmodelle (*.json);;Alle Dateien (*)</translation>
    </message>
</context>
<context>
    <name>tof::workbench::MainWindow</name>
    <message>
        <source>Frames</source>
        <translation>Bilder</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>&amp;Datei</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>&amp;Ansicht</translation>
    </message>
    <message>
        <source>F&amp;rame</source>
        <translation>B&amp;ild</translation>
    </message>
    <message>
        <source>Navigation</source>
        <translation>Navigation</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>&amp;Hilfe</translation>
    </message>
    <message>
        <source>ToF Workbench</source>
        <translation>ToF Workbench</translation>
    </message>
    <message>
        <source>&amp;Tools</source>
        <translation>&amp;Werkzeuge</translation>
    </message>
    <message>
        <source>Calibration</source>
        <translation>Kalibrierung</translation>
    </message>
    <message>
        <source>Preprocessing</source>
        <translation>Vorverarbeitung</translation>
    </message>
    <message>
        <source>Labels and Forest</source>
        <translation>Labels und Wald</translation>
    </message>
    <message>
        <source>&amp;Edit</source>
        <translation>&amp;Bearbeiten</translation>
    </message>
    <message>
        <source>Timeline</source>
        <translation>Zeitleiste</translation>
    </message>
    <message>
        <source>Frame %1: the forest is least sure around pixels %2..%3, %4..%5</source>
        <translation>Bild %1: Der Wald ist um die Pixel %2..%3, %4..%5 am unsichersten</translation>
    </message>
    <message>
        <source>Evaluation</source>
        <translation>Auswertung</translation>
    </message>
    <message>
        <source>Objects</source>
        <translation>Objekte</translation>
    </message>
    <message>
        <source>Workspace</source>
        <translation>Arbeitsbereich</translation>
    </message>
</context>
<context>
    <name>tof::workbench::MemoryLimitReaction</name>
    <message>
        <source>Frame memory limit</source>
        <translation>Speichergrenze für Bilder</translation>
    </message>
    <message>
        <source>Resident memory the workbench stays under while it keeps frames of the
recording in memory for fast browsing (MiB):</source>
        <translation>Arbeitsspeicher, unter dem die Workbench bleibt, während sie Bilder der
Aufnahme zum schnellen Blättern im Speicher hält (MiB):</translation>
    </message>
</context>
<context>
    <name>tof::workbench::MenuBuilders</name>
    <message>
        <source>&amp;New Project...</source>
        <translation>&amp;Neues Projekt...</translation>
    </message>
    <message>
        <source>Make a project: a folder that keeps your recordings&apos; labels, classes and models</source>
        <translation>Ein Projekt anlegen: ein Ordner, der Labels, Klassen und Modelle Ihrer Aufnahmen aufbewahrt</translation>
    </message>
    <message>
        <source>&amp;Open Project or Recording...</source>
        <translation>Projekt oder Aufnahme ö&amp;ffnen...</translation>
    </message>
    <message>
        <source>Open &amp;Recent</source>
        <translation>&amp;Zuletzt geöffnet</translation>
    </message>
    <message>
        <source>Save Project &amp;As...</source>
        <translation>Projekt speichern &amp;unter...</translation>
    </message>
    <message>
        <source>A copy of the project (labels, models and the recordings inside it) in a new folder</source>
        <translation>Eine Kopie des Projekts (Labels, Modelle und die Aufnahmen darin) in einem neuen Ordner</translation>
    </message>
    <message>
        <source>Open &amp;Demo Project</source>
        <translation>&amp;Demoprojekt öffnen</translation>
    </message>
    <message>
        <source>Ctrl+D</source>
        <translation>Ctrl+D</translation>
    </message>
    <message>
        <source>&amp;Import Recording...</source>
        <translation>Aufnahme &amp;importieren...</translation>
    </message>
    <message>
        <source>Ctrl+I</source>
        <translation>Ctrl+I</translation>
    </message>
    <message>
        <source>Import a recording from a sensor&apos;s or dataset&apos;s files (TUM, image folders, Azure Kinect folders and .mkv, PCD, NYU, SUN, Washington)</source>
        <translation>Eine Aufnahme aus den Dateien eines Sensors oder Datensatzes importieren (TUM, Bildordner, Azure-Kinect-Ordner und .mkv, PCD, NYU, SUN, Washington)</translation>
    </message>
    <message>
        <source>Add Recording to Pro&amp;ject...</source>
        <translation>Aufnahme zum Pro&amp;jekt hinzufügen...</translation>
    </message>
    <message>
        <source>A recording folder joins the project (other formats go through Import Recording)</source>
        <translation>Ein Aufnahmeordner kommt ins Projekt (andere Formate über Aufnahme importieren)</translation>
    </message>
    <message>
        <source>Remo&amp;ve Recording from Project</source>
        <translation>Aufnahme aus dem Projekt ent&amp;fernen</translation>
    </message>
    <message>
        <source>&amp;Export Model...</source>
        <translation>Modell &amp;exportieren...</translation>
    </message>
    <message>
        <source>Save the trained forest as a model file for tofcli predict, with a Markdown model card</source>
        <translation>Den trainierten Wald als Modelldatei für tofcli predict speichern, mit einer Modellkarte in Markdown</translation>
    </message>
    <message>
        <source>Export &amp;Predictions...</source>
        <translation>&amp;Vorhersagen exportieren...</translation>
    </message>
    <message>
        <source>The forest&apos;s labels, posteriors and uncertainty for every frame of the recording</source>
        <translation>Labels, A-posteriori-Wahrscheinlichkeiten und Unsicherheit des Waldes für jedes Bild der Aufnahme</translation>
    </message>
    <message>
        <source>Export &amp;Labels...</source>
        <translation>&amp;Labels exportieren...</translation>
    </message>
    <message>
        <source>The painted labels of the recording as palette PNGs with a class file</source>
        <translation>Die gemalten Labels der Aufnahme als Paletten-PNGs mit einer Klassendatei</translation>
    </message>
    <message>
        <source>Export Frame &amp;Cloud...</source>
        <translation>&amp;Punktwolke des Bildes exportieren...</translation>
    </message>
    <message>
        <source>Save &amp;Screenshot...</source>
        <translation>&amp;Bildschirmfoto speichern...</translation>
    </message>
    <message>
        <source>Ctrl+Shift+S</source>
        <translation>Ctrl+Shift+S</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>&amp;Beenden</translation>
    </message>
    <message>
        <source>&amp;Undo</source>
        <translation>&amp;Rückgängig</translation>
    </message>
    <message>
        <source>&amp;Redo</source>
        <translation>&amp;Wiederholen</translation>
    </message>
    <message>
        <source>&amp;Fit Image</source>
        <translation>Bild &amp;einpassen</translation>
    </message>
    <message>
        <source>F</source>
        <translation>F</translation>
    </message>
    <message>
        <source>&amp;Reset 3D View</source>
        <translation>3D-Ansicht &amp;zurücksetzen</translation>
    </message>
    <message>
        <source>Ctrl+R</source>
        <translation>Ctrl+R</translation>
    </message>
    <message>
        <source>Frame &amp;Memory Limit...</source>
        <translation>&amp;Speichergrenze für Bilder...</translation>
    </message>
    <message>
        <source>First Frame</source>
        <translation>Erstes Bild</translation>
    </message>
    <message>
        <source>Previous Frame</source>
        <translation>Vorheriges Bild</translation>
    </message>
    <message>
        <source>Next Frame</source>
        <translation>Nächstes Bild</translation>
    </message>
    <message>
        <source>Last Frame</source>
        <translation>Letztes Bild</translation>
    </message>
    <message>
        <source>&amp;Calibrate Rig...</source>
        <translation>Kamerasystem &amp;kalibrieren...</translation>
    </message>
    <message>
        <source>Ctrl+K</source>
        <translation>Ctrl+K</translation>
    </message>
    <message>
        <source>Calibrate the ToF and colour cameras from the checkerboard recording shown</source>
        <translation>ToF- und Farbkameras aus der gezeigten Schachbrett-Aufnahme kalibrieren</translation>
    </message>
    <message>
        <source>&amp;Preprocessing...</source>
        <translation>&amp;Vorverarbeitung...</translation>
    </message>
    <message>
        <source>Ctrl+P</source>
        <translation>Ctrl+P</translation>
    </message>
    <message>
        <source>Amplitude threshold, median filter and jump-edge removal, as the forests see the depth</source>
        <translation>Amplitudenschwelle, Medianfilter und Sprungkantenentfernung, so wie die Wälder die Tiefe sehen</translation>
    </message>
    <message>
        <source>&amp;Label and Train...</source>
        <translation>&amp;Labeln und Trainieren...</translation>
    </message>
    <message>
        <source>Ctrl+L</source>
        <translation>Ctrl+L</translation>
    </message>
    <message>
        <source>Paint classes on the frames and train a per-pixel forest on them</source>
        <translation>Klassen auf die Bilder malen und darauf einen pixelweisen Wald trainieren</translation>
    </message>
    <message>
        <source>&amp;Evaluate Models...</source>
        <translation>Modelle &amp;auswerten...</translation>
    </message>
    <message>
        <source>Ctrl+E</source>
        <translation>Ctrl+E</translation>
    </message>
    <message>
        <source>Two of the project&apos;s models side by side on the ground-truth frames nobody painted</source>
        <translation>Zwei Modelle des Projekts nebeneinander auf den Ground-Truth-Bildern, die niemand bemalt hat</translation>
    </message>
    <message>
        <source>&amp;User Guide</source>
        <translation>&amp;Benutzerhandbuch</translation>
    </message>
    <message>
        <source>&amp;About ToF Workbench</source>
        <translation>&amp;Über ToF Workbench</translation>
    </message>
    <message>
        <source>&amp;Objects...</source>
        <translation>&amp;Objekte...</translation>
    </message>
    <message>
        <source>Ctrl+Shift+O</source>
        <translation>Ctrl+Shift+O</translation>
    </message>
    <message>
        <source>The whole objects on the table in the frame shown, found and named by an object model</source>
        <translation>Die ganzen Objekte auf dem Tisch im gezeigten Bild, gefunden und von einem Objektmodell benannt</translation>
    </message>
    <message>
        <source>Load Object &amp;Model...</source>
        <translation>Objekt&amp;modell laden...</translation>
    </message>
    <message>
        <source>A model from tofcli objects train that names the objects found</source>
        <translation>Ein Modell von tofcli objects train, das die gefundenen Objekte benennt</translation>
    </message>
    <message>
        <source>Export &amp;Tracks...</source>
        <translation>&amp;Spuren exportieren...</translation>
    </message>
    <message>
        <source>The tracks of the recording shown as CSV or JSON (Objects panel, Track Recording)</source>
        <translation>Die Spuren der gezeigten Aufnahme als CSV oder JSON (Bereich Objekte, Aufnahme verfolgen)</translation>
    </message>
    <message>
        <source>Compare Object Cl&amp;assifiers...</source>
        <translation>Objektklassifikatoren ver&amp;gleichen...</translation>
    </message>
    <message>
        <source>Cross-validation of descriptor sets x classifiers on labelled object views</source>
        <translation>Kreuzvalidierung von Deskriptorsätzen x Klassifikatoren auf gelabelten Objektansichten</translation>
    </message>
    <message>
        <source>Export Object C&amp;rops...</source>
        <translation>Objekta&amp;usschnitte exportieren...</translation>
    </message>
    <message>
        <source>Every object of the recording shown as a colour crop and mask, one folder per class</source>
        <translation>Jedes Objekt der gezeigten Aufnahme als Farbausschnitt und Maske, ein Ordner je Klasse</translation>
    </message>
    <message>
        <source>Export &amp;Descriptor Table...</source>
        <translation>&amp;Deskriptortabelle exportieren...</translation>
    </message>
    <message>
        <source>Labelled object views described as ARFF (Weka) or CSV</source>
        <translation>Gelabelte Objektansichten beschrieben als ARFF (Weka) oder CSV</translation>
    </message>
    <message>
        <source>&amp;Save Object Model...</source>
        <translation>Objektmodell &amp;speichern...</translation>
    </message>
    <message>
        <source>The object model in use, loaded or learnt, for tofcli objects predict and track</source>
        <translation>Das verwendete Objektmodell, geladen oder gelernt, für tofcli objects predict und track</translation>
    </message>
    <message>
        <source>Parameter S&amp;weep...</source>
        <translation>Parameter-&amp;Durchlauf …</translation>
    </message>
    <message>
        <source>Ctrl+Shift+E</source>
        <translation>Ctrl+Shift+E</translation>
    </message>
    <message>
        <source>One forest per setting of one or two parameters, evaluated on held-out frames and plotted</source>
        <translation>Ein Wald je Einstellung von ein oder zwei Parametern, auf zurückgehaltenen Bildern bewertet und gezeichnet</translation>
    </message>
</context>
<context>
    <name>tof::workbench::ObjectLearningController</name>
    <message>
        <source>The project&apos;s collected object views cannot be read: %1</source>
        <translation>Die gesammelten Objektansichten des Projekts können nicht gelesen werden: %1</translation>
    </message>
    <message>
        <source>Learning keeps the views it collects in a project: make one (File &gt; New Project) or open one.</source>
        <translation>Das Lernen bewahrt die gesammelten Ansichten in einem Projekt auf: Legen Sie eines an (Datei &gt; Neues Projekt) oder öffnen Sie eines.</translation>
    </message>
    <message>
        <source>Name the object first (or pick a class the model knows).</source>
        <translation>Benennen Sie zuerst das Objekt (oder wählen Sie eine Klasse, die das Modell kennt).</translation>
    </message>
    <message>
        <source>Click the %1 in the 2D view.</source>
        <translation>Klicken Sie „%1“ in der 2D-Ansicht an.</translation>
    </message>
    <message numerus="yes">
        <source>%n view(s) collected. Press Learn to collect more.</source>
        <translation>
            <numerusform>%n Ansicht gesammelt. Drücken Sie Lernen, um mehr zu sammeln.</numerusform>
            <numerusform>%n Ansichten gesammelt. Drücken Sie Lernen, um mehr zu sammeln.</numerusform>
        </translation>
    </message>
    <message>
        <source>No object was found there: click inside one of the outlines.</source>
        <translation>Dort wurde kein Objekt gefunden: Klicken Sie in einen der Umrisse.</translation>
    </message>
    <message>
        <source>Looking for the moving object</source>
        <translation>Das bewegte Objekt wird gesucht</translation>
    </message>
    <message>
        <source>Frame %1: the %2 is neither where it was nor moving (%3).</source>
        <translation>Bild %1: „%2“ ist weder, wo es war, noch bewegt es sich (%3).</translation>
    </message>
    <message>
        <source>The view could not be kept: %1</source>
        <translation>Die Ansicht konnte nicht gespeichert werden: %1</translation>
    </message>
    <message numerus="yes">
        <source>Learning the %1: %n view(s) collected; step through the frames to collect more.</source>
        <translation>
            <numerusform>„%1“ wird gelernt: %n Ansicht gesammelt; gehen Sie durch die Bilder, um mehr zu sammeln.</numerusform>
            <numerusform>„%1“ wird gelernt: %n Ansichten gesammelt; gehen Sie durch die Bilder, um mehr zu sammeln.</numerusform>
        </translation>
    </message>
    <message>
        <source>The view could not be removed: %1</source>
        <translation>Die Ansicht konnte nicht entfernt werden: %1</translation>
    </message>
    <message>
        <source>%1, %2 frame %3 (%4)</source>
        <translation>%1, %2 Bild %3 (%4)</translation>
    </message>
    <message>
        <source>Learning the objects</source>
        <translation>Die Objekte werden gelernt</translation>
    </message>
    <message>
        <source>Learning from the views failed: %1</source>
        <translation>Das Lernen aus den Ansichten ist fehlgeschlagen: %1</translation>
    </message>
    <message numerus="yes">
        <source>%n view(s) of one object: learn a second one to tell them apart.</source>
        <translation>
            <numerusform>%n Ansicht eines Objekts: Lernen Sie ein zweites, um sie zu unterscheiden.</numerusform>
            <numerusform>%n Ansichten eines Objekts: Lernen Sie ein zweites, um sie zu unterscheiden.</numerusform>
        </translation>
    </message>
    <message>
        <source>from the views collected in this project</source>
        <translation>aus den in diesem Projekt gesammelten Ansichten</translation>
    </message>
    <message numerus="yes">
        <source>Learning the %1 (%n view(s)), but the model takes it for a %2 (%3 %): if it is the same object, learn it under one name and reject these views.</source>
        <translation>
            <numerusform>„%1“ wird gelernt (%n Ansicht), aber das Modell hält es für „%2“ (%3 %): Wenn es dasselbe Objekt ist, lernen Sie es unter einem Namen und verwerfen Sie diese Ansichten.</numerusform>
            <numerusform>„%1“ wird gelernt (%n Ansichten), aber das Modell hält es für „%2“ (%3 %): Wenn es dasselbe Objekt ist, lernen Sie es unter einem Namen und verwerfen Sie diese Ansichten.</numerusform>
        </translation>
    </message>
</context>
<context>
    <name>tof::workbench::ObjectsController</name>
    <message>
        <source>%1 of %2 views; %3 classes: %4; descriptors %5</source>
        <translation>%1 aus %2 Ansichten; %3 Klassen: %4; Deskriptoren %5</translation>
    </message>
    <message>
        <source>k-NN</source>
        <translation>k-NN</translation>
    </message>
    <message>
        <source>Random forest</source>
        <translation>Random Forest</translation>
    </message>
    <message>
        <source>Open a recording: the objects of the frame shown are found here.</source>
        <translation>Öffnen Sie eine Aufnahme: Hier werden die Objekte des gezeigten Bildes gefunden.</translation>
    </message>
    <message>
        <source>Finding objects</source>
        <translation>Objekte werden gesucht</translation>
    </message>
    <message>
        <source>Stopped.</source>
        <translation>Angehalten.</translation>
    </message>
    <message>
        <source>No objects: %1</source>
        <translation>Keine Objekte: %1</translation>
    </message>
    <message>
        <source>No objects in this frame: %1</source>
        <translation>Keine Objekte in diesem Bild: %1</translation>
    </message>
    <message numerus="yes">
        <source>%n object(s): found in %1 ms, named in %2 ms</source>
        <translation>
            <numerusform>%n Objekt: gefunden in %1 ms, benannt in %2 ms</numerusform>
            <numerusform>%n Objekte: gefunden in %1 ms, benannt in %2 ms</numerusform>
        </translation>
    </message>
    <message numerus="yes">
        <source>%n object(s) found in %1 ms. Load a model to name them.</source>
        <translation>
            <numerusform>%n Objekt in %1 ms gefunden. Laden Sie ein Modell, um es zu benennen.</numerusform>
            <numerusform>%n Objekte in %1 ms gefunden. Laden Sie ein Modell, um sie zu benennen.</numerusform>
        </translation>
    </message>
    <message>
        <source>Load object model</source>
        <translation>Objektmodell laden</translation>
    </message>
    <message>
        <source>Wait for the job running now (status bar) to end, or cancel it.</source>
        <translation>Warten Sie, bis die laufende Aufgabe (Statusleiste) endet, oder brechen Sie sie ab.</translation>
    </message>
    <message>
        <source>Reading the object model</source>
        <translation>Das Objektmodell wird gelesen</translation>
    </message>
    <message>
        <source>Object model %1 loaded</source>
        <translation>Objektmodell %1 geladen</translation>
    </message>
    <message>
        <source>%1 track(s) over %2 frame(s): lost %3 time(s), found again %4 time(s), %5 ended lost. Tracking %6 ms a frame; segmentation and recognition on %7 frame(s), %8 ms each.</source>
        <translation>%1 Spur(en) über %2 Bild(er): %3-mal verloren, %4-mal wiedergefunden, %5 zuletzt verloren. Verfolgung %6 ms je Bild; Segmentierung und Erkennung auf %7 Bild(ern), je %8 ms.</translation>
    </message>
    <message>
        <source>Track recording</source>
        <translation>Aufnahme verfolgen</translation>
    </message>
    <message>
        <source>Open a recording first.</source>
        <translation>Zuerst eine Aufnahme öffnen.</translation>
    </message>
    <message>
        <source>Tracking objects</source>
        <translation>Objekte werden verfolgt</translation>
    </message>
    <message>
        <source>Tracking stopped; the tracks before it are kept.</source>
        <translation>Verfolgung angehalten; die Spuren bis dahin bleiben erhalten.</translation>
    </message>
    <message>
        <source>Tracking failed: %1</source>
        <translation>Verfolgung fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>Tracked %1 object(s) over %2 frame(s)</source>
        <translation>%1 Objekt(e) über %2 Bild(er) verfolgt</translation>
    </message>
    <message>
        <source>Export tracks</source>
        <translation>Spuren exportieren</translation>
    </message>
    <message>
        <source>Track the recording first (Objects panel, Track Recording).</source>
        <translation>Zuerst die Aufnahme verfolgen (Bereich Objekte, Aufnahme verfolgen).</translation>
    </message>
    <message>
        <source>Wrote %1</source>
        <translation>%1 geschrieben</translation>
    </message>
    <message>
        <source>Learnt model</source>
        <translation>Gelerntes Modell</translation>
    </message>
    <message>
        <source>Save object model</source>
        <translation>Objektmodell speichern</translation>
    </message>
    <message>
        <source>There is no model: load one, or learn objects first.</source>
        <translation>Es gibt kein Modell: Laden Sie eines oder lernen Sie zuerst Objekte.</translation>
    </message>
    <message>
        <source>%1 = &apos;%2&apos; is not a number</source>
        <translation>%1 = &apos;%2&apos; ist keine Zahl</translation>
    </message>
    <message>
        <source>%1 = &apos;%2&apos; is not a whole number</source>
        <translation>%1 = &apos;%2&apos; ist keine ganze Zahl</translation>
    </message>
    <message>
        <source>The Objects workspace&apos;s segmentation settings kept from the last session were not used (%1 in %2): the defaults are.</source>
        <translation>Die in der letzten Sitzung gespeicherten Segmentierungseinstellungen des Objekte-Arbeitsbereichs wurden nicht verwendet (%1 in %2): Es gelten die Voreinstellungen.</translation>
    </message>
</context>
<context>
    <name>tof::workbench::OpenReaction</name>
    <message>
        <source>Open Project or Recording Folder</source>
        <translation>Projekt- oder Aufnahmeordner öffnen</translation>
    </message>
</context>
<context>
    <name>tof::workbench::ProjectController</name>
    <message>
        <source>Recording of the project to show</source>
        <translation>Anzuzeigende Aufnahme des Projekts</translation>
    </message>
    <message>
        <source>ToF Workbench</source>
        <translation>ToF Workbench</translation>
    </message>
    <message>
        <source>No recording yet: File &gt; Add Recording to Project</source>
        <translation>Noch keine Aufnahme: Datei &gt; Aufnahme zum Projekt hinzufügen</translation>
    </message>
    <message>
        <source>None of the project&apos;s recordings can be read</source>
        <translation>Keine der Aufnahmen des Projekts ist lesbar</translation>
    </message>
    <message>
        <source>Cannot open</source>
        <translation>Öffnen nicht möglich</translation>
    </message>
    <message>
        <source>Opened %1; cannot read: %2</source>
        <translation>%1 geöffnet; nicht lesbar: %2</translation>
    </message>
    <message>
        <source>Opened %1</source>
        <translation>%1 geöffnet</translation>
    </message>
    <message>
        <source>Cannot reopen the recording</source>
        <translation>Die Aufnahme lässt sich nicht wieder öffnen</translation>
    </message>
    <message numerus="yes">
        <source>The calibration is used by %n recording(s)</source>
        <translation>
            <numerusform>Die Kalibrierung gilt für %n Aufnahme</numerusform>
            <numerusform>Die Kalibrierung gilt für %n Aufnahmen</numerusform>
        </translation>
    </message>
    <message>
        <source>; left alone (other cameras): %1</source>
        <translation>; unverändert (andere Kameras): %1</translation>
    </message>
    <message>
        <source>Cannot open recording</source>
        <translation>Aufnahme kann nicht geöffnet werden</translation>
    </message>
    <message>
        <source>Frames kept in memory: up to %1 MiB in all</source>
        <translation>Bilder im Speicher: insgesamt bis zu %1 MiB</translation>
    </message>
    <message>
        <source>Cannot read frame</source>
        <translation>Bild kann nicht gelesen werden</translation>
    </message>
    <message>
        <source>Frame %1 / %2   loading...</source>
        <translation>Bild %1 / %2   wird geladen...</translation>
    </message>
    <message>
        <source>Frame %1 / %2   valid depth %3 %</source>
        <translation>Bild %1 / %2   gültige Tiefe %3 %</translation>
    </message>
    <message>
        <source>New Project</source>
        <translation>Neues Projekt</translation>
    </message>
    <message>
        <source>Made the project %1 in %2</source>
        <translation>Projekt %1 in %2 angelegt</translation>
    </message>
    <message>
        <source>Save Project As</source>
        <translation>Projekt speichern unter</translation>
    </message>
    <message>
        <source>No project is open (File &gt; New Project makes one).</source>
        <translation>Kein Projekt geöffnet (Datei &gt; Neues Projekt legt eines an).</translation>
    </message>
    <message>
        <source>Busy: save again when the running job has finished.</source>
        <translation>Beschäftigt: Bitte erneut speichern, wenn die laufende Aufgabe beendet ist.</translation>
    </message>
    <message>
        <source>Saving a copy of the project</source>
        <translation>Eine Kopie des Projekts wird gespeichert</translation>
    </message>
    <message>
        <source>Saved a copy of the project in %1; it is the project open now</source>
        <translation>Kopie des Projekts in %1 gespeichert; sie ist jetzt das geöffnete Projekt</translation>
    </message>
    <message>
        <source>Add Recording</source>
        <translation>Aufnahme hinzufügen</translation>
    </message>
    <message>
        <source>No project is open: File &gt; New Project makes one (it can add the recording shown).</source>
        <translation>Kein Projekt geöffnet: Datei &gt; Neues Projekt legt eines an (es kann die gezeigte Aufnahme hinzufügen).</translation>
    </message>
    <message>
        <source>Cannot add the recording</source>
        <translation>Die Aufnahme kann nicht hinzugefügt werden</translation>
    </message>
    <message>
        <source>Remove Recording</source>
        <translation>Aufnahme entfernen</translation>
    </message>
    <message>
        <source>Removed &apos;%1&apos; from the project; its labels stay in %2</source>
        <translation>&apos;%1&apos; aus dem Projekt entfernt; die Labels bleiben in %2</translation>
    </message>
    <message>
        <source>Locate Recording</source>
        <translation>Aufnahme suchen</translation>
    </message>
    <message>
        <source>Recording Not Found</source>
        <translation>Aufnahme nicht gefunden</translation>
    </message>
    <message>
        <source>The project&apos;s recording &apos;%1&apos; is not at %2 (moved or deleted?). Its labels are kept. Locate the recording now?</source>
        <translation>Die Aufnahme &apos;%1&apos; des Projekts liegt nicht mehr in %2 (verschoben oder gelöscht?). Ihre Labels bleiben erhalten. Die Aufnahme jetzt suchen?</translation>
    </message>
    <message>
        <source>Where is &apos;%1&apos; now?</source>
        <translation>Wo liegt &apos;%1&apos; jetzt?</translation>
    </message>
    <message>
        <source>%1 (not found)</source>
        <translation>%1 (nicht gefunden)</translation>
    </message>
    <message>
        <source>(nothing opened yet)</source>
        <translation>(noch nichts geöffnet)</translation>
    </message>
    <message>
        <source>Clear the List</source>
        <translation>Liste leeren</translation>
    </message>
    <message>
        <source>Checking the recording&apos;s depth</source>
        <translation>Die Tiefe der Aufnahme wird geprüft</translation>
    </message>
    <message>
        <source>Check the depth of this recording: %1</source>
        <translation>Prüfen Sie die Tiefe dieser Aufnahme: %1</translation>
    </message>
    <message>
        <source>Opened %1. %2</source>
        <translation>%1 geöffnet. %2</translation>
    </message>
    <message>
        <source>%1 is open in another program: %2 (pid %3 on host %4, since %5). Close it there first: two windows writing one project would overwrite each other&apos;s labels. Nothing was changed.</source>
        <translation>%1 ist in einem anderen Programm geöffnet: %2 (PID %3 auf Rechner %4, seit %5). Schließen Sie es dort zuerst: Zwei Fenster, die in ein Projekt schreiben, würden sich gegenseitig die Labels überschreiben. Es wurde nichts geändert.</translation>
    </message>
    <message>
        <source>%1 is open in another program (its lock file %2 does not say which). Close it there first: two windows writing one project would overwrite each other&apos;s labels. Nothing was changed.</source>
        <translation>%1 ist in einem anderen Programm geöffnet (seine Sperrdatei %2 sagt nicht, in welchem). Schließen Sie es dort zuerst: Zwei Fenster, die in ein Projekt schreiben, würden sich gegenseitig die Labels überschreiben. Es wurde nichts geändert.</translation>
    </message>
    <message>
        <source>Its folder cannot be written (%1): you can look at everything, but nothing painted, no class and no model can be saved in it. File &gt; Save Project As makes a copy that can.</source>
        <translation>Sein Ordner ist nicht beschreibbar (%1): Sie können alles ansehen, aber weder Gemaltes noch Klassen noch Modelle können darin gespeichert werden. Datei &gt; Projekt speichern unter legt eine Kopie an, in der das geht.</translation>
    </message>
    <message>
        <source>Finishing the class edit before opening %1...</source>
        <translation>Die Klassenänderung wird fertig geschrieben, danach öffnet sich %1...</translation>
    </message>
    <message>
        <source>%1 opens once the class edit is written; save then.</source>
        <translation>%1 öffnet sich, sobald die Klassenänderung geschrieben ist; dann bitte speichern.</translation>
    </message>
</context>
<context>
    <name>tof::workbench::Reaction</name>
    <message>
        <source>Busy: export again when the running job has finished</source>
        <translation>Beschäftigt: Exportieren Sie erneut, wenn die laufende Arbeit fertig ist</translation>
    </message>
    <message>
        <source>busy</source>
        <translation>beschäftigt</translation>
    </message>
</context>
<context>
    <name>tof::workbench::RemoveRecordingReaction</name>
    <message>
        <source>Remove Recording</source>
        <translation>Aufnahme entfernen</translation>
    </message>
    <message>
        <source>Remove &apos;%1&apos; from the project? Its recording stays where it is, and its labels stay in the project folder until you delete them; adding it again brings them back.</source>
        <translation>&apos;%1&apos; aus dem Projekt entfernen? Die Aufnahme bleibt, wo sie ist, und ihre Labels bleiben im Projektordner, bis Sie sie löschen; wird sie wieder hinzugefügt, sind sie wieder da.</translation>
    </message>
</context>
<context>
    <name>tof::workbench::SaveObjectModelReaction</name>
    <message>
        <source>Save Object Model</source>
        <translation>Objektmodell speichern</translation>
    </message>
    <message>
        <source>Object models (*.json)</source>
        <translation>Objektmodelle (*.json)</translation>
    </message>
</context>
<context>
    <name>tof::workbench::SaveProjectAsReaction</name>
    <message>
        <source>Save Project As (a new folder)</source>
        <translation>Projekt speichern unter (ein neuer Ordner)</translation>
    </message>
</context>
<context>
    <name>tof::workbench::ScreenshotReaction</name>
    <message>
        <source>Save Screenshot</source>
        <translation>Bildschirmfoto speichern</translation>
    </message>
    <message>
        <source>PNG images (*.png)</source>
        <translation>PNG-Bilder (*.png)</translation>
    </message>
    <message>
        <source>Screenshot</source>
        <translation>Bildschirmfoto</translation>
    </message>
    <message>
        <source>Could not write %1</source>
        <translation>%1 konnte nicht geschrieben werden</translation>
    </message>
</context>
<context>
    <name>tof::workbench::StreamRegistry</name>
    <message>
        <source>Depth</source>
        <translation>Tiefe</translation>
    </message>
    <message>
        <source>Amplitude</source>
        <translation>Amplitude</translation>
    </message>
    <message>
        <source>Confidence</source>
        <translation>Konfidenz</translation>
    </message>
    <message>
        <source>Colour</source>
        <translation>Farbe</translation>
    </message>
    <message>
        <source>Colour (camera %1)</source>
        <translation>Farbe (Kamera %1)</translation>
    </message>
    <message>
        <source>Colour on depth grid</source>
        <translation>Farbe auf dem Tiefenraster</translation>
    </message>
    <message>
        <source>Ground truth</source>
        <translation>Referenzlabels</translation>
    </message>
    <message>
        <source>Preprocessed depth</source>
        <translation>Vorverarbeitete Tiefe</translation>
    </message>
    <message>
        <source>Forest uncertainty</source>
        <translation>Unsicherheit des Waldes</translation>
    </message>
    <message>
        <source>Forest: probability of the chosen class</source>
        <translation>Wald: Wahrscheinlichkeit der gewählten Klasse</translation>
    </message>
    <message>
        <source>Forest margin</source>
        <translation>Abstand des Waldes</translation>
    </message>
    <message>
        <source>This recording has no amplitude (IR) images</source>
        <translation>Diese Aufnahme hat keine Amplitudenbilder (IR)</translation>
    </message>
    <message>
        <source>This recording has no confidence images</source>
        <translation>Diese Aufnahme hat keine Konfidenzbilder</translation>
    </message>
    <message>
        <source>This recording has no colour camera %1</source>
        <translation>Diese Aufnahme hat keine Farbkamera %1</translation>
    </message>
    <message>
        <source>This recording has no colour camera</source>
        <translation>Diese Aufnahme hat keine Farbkamera</translation>
    </message>
    <message>
        <source>This recording has no ground-truth labels</source>
        <translation>Diese Aufnahme hat keine Ground-Truth-Labels</translation>
    </message>
</context>
<context>
    <name>tof::workbench::SweepController</name>
    <message>
        <source>Busy: run the sweep when the job running now (%1) has finished.</source>
        <translation>Beschäftigt: den Durchlauf starten, wenn die laufende Arbeit (%1) fertig ist.</translation>
    </message>
    <message>
        <source>a sweep</source>
        <translation>ein Durchlauf</translation>
    </message>
    <message>
        <source>training, prediction or an export</source>
        <translation>Training, Vorhersage oder ein Export</translation>
    </message>
    <message>
        <source>Open a project with painted labels, or a recording with ground truth, to sweep on.</source>
        <translation>Ein Projekt mit gemalten Labels oder eine Aufnahme mit Ground Truth öffnen, um darauf einen Durchlauf zu machen.</translation>
    </message>
    <message>
        <source>A class edit is being written to the label files: sweep when it has finished.</source>
        <translation>Eine Klassenänderung wird in die Label-Dateien geschrieben: den Durchlauf starten, wenn sie fertig ist.</translation>
    </message>
    <message>
        <source>A recording without a project trains on its ground truth, so it has no unpainted frames to evaluate on: hold out every n-th frame.</source>
        <translation>Eine Aufnahme ohne Projekt trainiert auf ihrer Ground Truth und hat darum keine unbemalten Bilder zur Bewertung: jedes n-te Bild zurückhalten.</translation>
    </message>
    <message>
        <source>No frame of the project carries painted labels yet: paint some, then sweep.</source>
        <translation>Noch kein Bild des Projekts trägt gemalte Labels: einige malen, dann den Durchlauf starten.</translation>
    </message>
    <message>
        <source>The recording has no ground-truth frames to train on.</source>
        <translation>Die Aufnahme hat keine Ground-Truth-Bilder zum Trainieren.</translation>
    </message>
    <message>
        <source>No frame is left to evaluate on (%1: none). Hold out every n-th painted frame instead: those frames are then not trained on.</source>
        <translation>Kein Bild bleibt zur Bewertung (%1: keine). Stattdessen jedes n-te bemalte Bild zurückhalten: auf diesen Bildern wird dann nicht trainiert.</translation>
    </message>
    <message>
        <source>about %1 from the last training here (%2 each); measured again after the first setting</source>
        <translation>etwa %1 nach dem letzten Training hier (%2 je Einstellung); nach der ersten Einstellung neu gemessen</translation>
    </message>
    <message>
        <source>the time it takes is measured on the first setting</source>
        <translation>die Dauer wird an der ersten Einstellung gemessen</translation>
    </message>
    <message numerus="yes">
        <source>%n setting(s), trained on %1 labelled frame(s) and evaluated on %2 held out (%3); %4.</source>
        <translation>
            <numerusform>%n Einstellung, trainiert auf %1 gelabelten Bildern und bewertet auf %2 zurückgehaltenen (%3); %4.</numerusform>
            <numerusform>%n Einstellungen, trainiert auf %1 gelabelten Bildern und bewertet auf %2 zurückgehaltenen (%3); %4.</numerusform>
        </translation>
    </message>
    <message>
        <source>Parameter Sweep</source>
        <translation>Parameter-Durchlauf</translation>
    </message>
    <message>
        <source>This sweep trains %1 forests: %2.

Finished settings are kept if you stop it. Start it?</source>
        <translation>Dieser Durchlauf trainiert %1 Wälder: %2.

Fertige Einstellungen bleiben, wenn Sie ihn anhalten. Starten?</translation>
    </message>
    <message>
        <source>Waiting for the label files being written...</source>
        <translation>Warte auf die Label-Dateien, die geschrieben werden …</translation>
    </message>
    <message>
        <source>Not started: another job took the foreground. Run the sweep again when it has finished.</source>
        <translation>Nicht gestartet: eine andere Arbeit läuft im Vordergrund. Den Durchlauf erneut starten, wenn sie fertig ist.</translation>
    </message>
    <message>
        <source>Training the first setting...</source>
        <translation>Trainiere die erste Einstellung …</translation>
    </message>
    <message>
        <source>Parameter sweep</source>
        <translation>Parameter-Durchlauf</translation>
    </message>
    <message>
        <source>%1 of %2 settings done in %3</source>
        <translation>%1 von %2 Einstellungen fertig in %3</translation>
    </message>
    <message>
        <source>; about %1 left</source>
        <translation>; noch etwa %1</translation>
    </message>
    <message>
        <source>The sweep failed after %1 of %2 settings.</source>
        <translation>Der Durchlauf ist nach %1 von %2 Einstellungen gescheitert.</translation>
    </message>
    <message>
        <source>Stopped: %1 of %2 settings finished</source>
        <translation>Angehalten: %1 von %2 Einstellungen fertig</translation>
    </message>
    <message numerus="yes">
        <source>%n setting(s) in %1</source>
        <translation>
            <numerusform>%n Einstellung in %1</numerusform>
            <numerusform>%n Einstellungen in %1</numerusform>
        </translation>
    </message>
    <message>
        <source>; best class average %1 at %2</source>
        <translation>; bestes Klassenmittel %1 bei %2</translation>
    </message>
    <message numerus="yes">
        <source>; %n model(s) added to the project&apos;s history</source>
        <translation>
            <numerusform>; %n Modell zum Verlauf des Projekts hinzugefügt</numerusform>
            <numerusform>; %n Modelle zum Verlauf des Projekts hinzugefügt</numerusform>
        </translation>
    </message>
    <message>
        <source>sweep (%1)</source>
        <translation>Durchlauf (%1)</translation>
    </message>
    <message>
        <source>Train and Live now use the chosen setting (%1); the Labels panel shows it.</source>
        <translation>Trainieren und Live verwenden jetzt die gewählte Einstellung (%1); die Label-Leiste zeigt sie.</translation>
    </message>
    <message>
        <source>Training settings from the sweep: %1</source>
        <translation>Trainingseinstellungen aus dem Durchlauf: %1</translation>
    </message>
    <message>
        <source>This sweep kept no models (a recording without a project).</source>
        <translation>Dieser Durchlauf hat keine Modelle behalten (eine Aufnahme ohne Projekt).</translation>
    </message>
    <message>
        <source>The model of this setting is no longer in the project&apos;s history.</source>
        <translation>Das Modell dieser Einstellung ist nicht mehr im Verlauf des Projekts.</translation>
    </message>
    <message numerus="yes">
        <source>; evaluated on %n held-out frame(s)</source>
        <translation>
            <numerusform>; bewertet auf %n zurückgehaltenen Bild</numerusform>
            <numerusform>; bewertet auf %n zurückgehaltenen Bildern</numerusform>
        </translation>
    </message>
</context>
<context>
    <name>tof::workbench::TrainingController</name>
    <message>
        <source>Label next: train a forest to rank this recording&apos;s frames.</source>
        <translation>Als Nächstes labeln: Trainieren Sie einen Wald, um die Bilder dieser Aufnahme zu ordnen.</translation>
    </message>
    <message>
        <source>The forest was trained with class &apos;%1&apos;, which has changed; train again.</source>
        <translation>Der Wald wurde mit der Klasse &apos;%1&apos; trainiert, die sich geändert hat; bitte neu trainieren.</translation>
    </message>
    <message>
        <source>Choose models of the project&apos;s history (train one first).</source>
        <translation>Wählen Sie Modelle aus dem Verlauf des Projekts (trainieren Sie zuerst eines).</translation>
    </message>
    <message>
        <source>This recording has no ground truth to evaluate on; choose one that has.</source>
        <translation>Diese Aufnahme hat keine Ground Truth zum Auswerten; wählen Sie eine mit Ground Truth.</translation>
    </message>
    <message>
        <source>Busy: evaluate again when the running job has finished.</source>
        <translation>Beschäftigt: Werten Sie erneut aus, wenn die laufende Arbeit fertig ist.</translation>
    </message>
    <message>
        <source>Every frame carries painted labels: no frame is left that the models were not trained on.</source>
        <translation>Jedes Bild trägt gemalte Labels: Es bleibt kein Bild, auf dem die Modelle nicht trainiert wurden.</translation>
    </message>
    <message>
        <source>Evaluating models</source>
        <translation>Werte Modelle aus</translation>
    </message>
    <message numerus="yes">
        <source>On %n ground-truth frame(s) without painted labels (%1 pixels).</source>
        <translation>
            <numerusform>Auf %n Ground-Truth-Bild ohne gemalte Labels (%1 Pixel).</numerusform>
            <numerusform>Auf %n Ground-Truth-Bildern ohne gemalte Labels (%1 Pixel).</numerusform>
        </translation>
    </message>
    <message>
        <source>Evaluation failed: %1</source>
        <translation>Auswertung fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>%1: %2 pixels, %3 classes, %4 ms%5</source>
        <translation>%1: %2 Pixel, %3 Klassen, %4 ms%5</translation>
    </message>
    <message>
        <source>, out-of-bag %1 %</source>
        <translation>, Out-of-Bag %1 %</translation>
    </message>
    <message>
        <source> (live)</source>
        <translation> (live)</translation>
    </message>
    <message>
        <source>Model not kept in the project: %1</source>
        <translation>Modell nicht im Projekt aufbewahrt: %1</translation>
    </message>
    <message>
        <source>Restore model</source>
        <translation>Modell wiederherstellen</translation>
    </message>
    <message>
        <source>Restored %1</source>
        <translation>%1 wiederhergestellt</translation>
    </message>
    <message>
        <source>Label next: ranking the frames...</source>
        <translation>Als Nächstes labeln: ordne die Bilder...</translation>
    </message>
    <message>
        <source>Ranking frames</source>
        <translation>Ordne Bilder</translation>
    </message>
    <message>
        <source>Label next: %1</source>
        <translation>Als Nächstes labeln: %1</translation>
    </message>
    <message>
        <source>Open a project to train on its labels.</source>
        <translation>Ein Projekt öffnen, um auf seinen Labels zu trainieren.</translation>
    </message>
    <message>
        <source>Cannot read the labels: %1</source>
        <translation>Labels nicht lesbar: %1</translation>
    </message>
    <message>
        <source>Paint at least two classes to train (%1 so far).</source>
        <translation>Zum Trainieren mindestens zwei Klassen malen (bisher %1).</translation>
    </message>
    <message>
        <source>Training the forest</source>
        <translation>Der Wald wird trainiert</translation>
    </message>
    <message>
        <source>Preparing the features of frame %1 (%2 of %3)...</source>
        <translation>Merkmale von Bild %1 werden vorbereitet (%2 von %3)...</translation>
    </message>
    <message>
        <source>Training the forest...</source>
        <translation>Der Wald wird trainiert...</translation>
    </message>
    <message>
        <source>A training finished for data that has changed since; it was dropped. %1</source>
        <translation>Ein Training für inzwischen geänderte Daten ist fertig geworden; es wurde verworfen. %1</translation>
    </message>
    <message>
        <source>Trained on %1 pixels of %2 frame(s) in %3 ms; %4 classes.</source>
        <translation>Trainiert auf %1 Pixeln aus %2 Bild(ern) in %3 ms; %4 Klassen.</translation>
    </message>
    <message>
        <source> Out-of-bag accuracy %1 % (class average %2 %; optimistic: neighbouring pixels are alike).</source>
        <translation> Out-of-Bag-Genauigkeit %1 % (Klassenmittel %2 %; optimistisch: benachbarte Pixel ähneln sich).</translation>
    </message>
    <message>
        <source> Live mode: %1 of the %2 labelled grid pixels (a coarser grid beyond %3; Train uses them all).</source>
        <translation> Live-Modus: %1 der %2 beschrifteten Rasterpixel (ab %3 ein gröberes Raster; Trainieren nutzt alle).</translation>
    </message>
    <message>
        <source>Training failed: %1</source>
        <translation>Training fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>Predicting</source>
        <translation>Vorhersage</translation>
    </message>
    <message>
        <source>Prediction failed: %1</source>
        <translation>Vorhersage fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>Preparing the frame for the decision path...</source>
        <translation>Bereite das Bild für den Entscheidungspfad vor …</translation>
    </message>
    <message>
        <source>Preparing the decision path</source>
        <translation>Entscheidungspfad wird vorbereitet</translation>
    </message>
    <message>
        <source>The decision path could not be made: %1</source>
        <translation>Der Entscheidungspfad konnte nicht erstellt werden: %1</translation>
    </message>
    <message>
        <source>pixel (%1, %2)</source>
        <translation>Pixel (%1, %2)</translation>
    </message>
    <message>
        <source>pixel (%1, %2), classified at (%3, %4)</source>
        <translation>Pixel (%1, %2), klassifiziert bei (%3, %4)</translation>
    </message>
    <message>
        <source>: not classified (no valid depth there)</source>
        <translation>: nicht klassifiziert (dort keine gültige Tiefe)</translation>
    </message>
    <message numerus="yes">
        <source>: %1 (mean of %n tree(s))</source>
        <translation>
            <numerusform>: %1 (Mittel von %n Baum)</numerusform>
            <numerusform>: %1 (Mittel von %n Bäumen)</numerusform>
        </translation>
    </message>
    <message>
        <source>tree %1 -&gt; %2, leaf at depth %3</source>
        <translation>Baum %1 -&gt; %2, Blatt in Tiefe %3</translation>
    </message>
    <message>
        <source>missing</source>
        <translation>fehlt</translation>
    </message>
    <message>
        <source>goes right</source>
        <translation>geht nach rechts</translation>
    </message>
</context>
<context>
    <name>tof::workbench::UserGuideReaction</name>
    <message>
        <source>User Guide</source>
        <translation>Benutzerhandbuch</translation>
    </message>
    <message>
        <source>The user guide is not installed (share/doc/tofworkbench/guide).</source>
        <translation>Das Benutzerhandbuch ist nicht installiert (share/doc/tofworkbench/guide).</translation>
    </message>
    <message>
        <source>No browser could open %1</source>
        <translation>Kein Browser konnte %1 öffnen</translation>
    </message>
</context>
<context>
    <name>tof::workbench::Workspaces</name>
    <message>
        <source>Browse</source>
        <translation>Durchsehen</translation>
    </message>
    <message>
        <source>Label &amp;&amp; Train</source>
        <translation>Labeln &amp;&amp; Trainieren</translation>
    </message>
    <message>
        <source>Calibrate</source>
        <translation>Kalibrieren</translation>
    </message>
    <message>
        <source>Evaluate &amp;&amp; Tune</source>
        <translation>Auswerten &amp;&amp; Abstimmen</translation>
    </message>
    <message>
        <source>Objects</source>
        <translation>Objekte</translation>
    </message>
    <message>
        <source>&amp;Workspace</source>
        <translation>&amp;Arbeitsbereich</translation>
    </message>
    <message>
        <source>The frames, the timeline and the two views: looking through a recording</source>
        <translation>Die Bilder, die Zeitleiste und die beiden Ansichten: eine Aufnahme durchsehen</translation>
    </message>
    <message>
        <source>Painting classes and training the per-pixel forest</source>
        <translation>Klassen malen und den Pixel-Wald trainieren</translation>
    </message>
    <message>
        <source>Calibrating the rig from the checkerboard recording shown</source>
        <translation>Das Kamerasystem aus der gezeigten Schachbrettaufnahme kalibrieren</translation>
    </message>
    <message>
        <source>Two models side by side, and the forest&apos;s settings</source>
        <translation>Zwei Modelle nebeneinander und die Einstellungen des Waldes</translation>
    </message>
    <message>
        <source>The whole objects on the table: found, named, learnt and tracked</source>
        <translation>Die ganzen Objekte auf dem Tisch: gefunden, benannt, gelernt und verfolgt</translation>
    </message>
    <message>
        <source>&amp;Reset Layouts</source>
        <translation>Anordnungen &amp;zurücksetzen</translation>
    </message>
    <message>
        <source>Every workspace back to its own panels at their first sizes</source>
        <translation>Jeder Arbeitsbereich wieder mit seinen eigenen Bereichen in ihrer ersten Größe</translation>
    </message>
</context>
</TS>
