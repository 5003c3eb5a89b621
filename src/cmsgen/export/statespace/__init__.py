"""The state-space export: first-order form of the linear model (method III), its modal form
and the files (.npz/.mat/.json) written for controller design."""
