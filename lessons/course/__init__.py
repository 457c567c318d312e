"""The course: one module per lesson (lNN_<slug>.py), found by lessons.catalog."""
