"""Panels: GUI text and groups of controls that pages share."""
