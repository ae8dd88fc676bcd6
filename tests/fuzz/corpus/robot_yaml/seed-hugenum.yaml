format_version: 1
name: x
mass_kg: 1e400
legs: []
