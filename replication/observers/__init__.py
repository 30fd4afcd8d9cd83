"""One module per design algorithm, named after the system class (see ARCHITECTURE.md)."""
