"""Rendering: tables and results to Markdown, CSV, PNG and HTML. Knows nothing of how they
were computed."""
