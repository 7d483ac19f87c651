# Fuzz targets (label fuzz): see fuzz_scenario.cpp.
