"""The C emitter: CasADi functions to C sources, cmsgen's hand-written C kernels (reached as
external functions), compilation into ``lib<name>.so``."""
