"""The screen of a program's interface (thesis §3.3), pure: board.py (what the
program put on its areas, with histories), layout.py (placement, display list,
hit tests), strokes.py (the display list as lines for the ReGIS/VS100 devices)."""
