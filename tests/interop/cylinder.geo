// Cylinder of radius 0.5 and height 2 along z (OpenCASCADE), mesh size from -clmax.
SetFactory("OpenCASCADE");
Cylinder(1) = {0, 0, 0, 0, 0, 2, 0.5};
