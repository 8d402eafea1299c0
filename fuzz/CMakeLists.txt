# RapidCheck properties live here; libFuzzer harnesses are built with REVMESH_LIBFUZZER.
