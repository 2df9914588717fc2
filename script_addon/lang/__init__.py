"""The Script language: grammar, parser and compiler to Python code objects."""
