"""The study report: numbers (compute), the document model and its HTML/Markdown renderers, the builder."""
