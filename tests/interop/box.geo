// Box [0,1]x[0,1]x[0,2] (OpenCASCADE), mesh size from -clmax.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 2};
