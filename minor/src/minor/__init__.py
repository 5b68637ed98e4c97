"""minor: PF-TinySLAM tools in Python (simulator, evaluation, map files)."""
