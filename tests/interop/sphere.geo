// Unit sphere (OpenCASCADE), mesh size from -clmax.
SetFactory("OpenCASCADE");
Sphere(1) = {0, 0, 0, 1};
