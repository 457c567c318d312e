"""The app's own pages (importing this registers them)."""
