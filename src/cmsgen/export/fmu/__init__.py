"""FMI 2.0 / 3.0 Model Exchange FMUs of a generated library (``cmsgen fmu``)."""
