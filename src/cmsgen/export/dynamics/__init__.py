"""The nonlinear dynamics of a structure as CasADi functions for code generation: body terms,
the structured mass matrix and equations of motion, the library's function set."""
