"""The problem-file schema, one module per device plus the shared pieces."""
