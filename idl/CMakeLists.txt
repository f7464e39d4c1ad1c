# The DDS contract: hil.idl compiled to C by Cyclone's idlc.
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET hil_idl FILES hil.idl WARNINGS no-implicit-extensibility)
