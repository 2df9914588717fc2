"""The Script runtime: interpreter session, event tree, runaway guard, printf."""
