Header header
ReflectiveSurface[] surfaces
