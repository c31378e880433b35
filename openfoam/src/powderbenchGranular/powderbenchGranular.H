/*---------------------------------------------------------------------------*\
    powderbench: granular sub-models for Debian's twoPhaseEulerFoam v1912.

Description
    Library-wide information of libpowderbenchGranular.so (version string,
    debug switch "powderbenchGranular"). The sub-models live in one folder
    each, like the stock kineticTheoryModels families; see openfoam/README.md.

Usage
    In system/controlDict, with build/lib on LD_LIBRARY_PATH
    (scripts/openfoam-run-env.sh):
        libs ("libpowderbenchGranular.so");

SourceFiles
    powderbenchGranular.C

\*---------------------------------------------------------------------------*/

#ifndef powderbenchGranular_H
#define powderbenchGranular_H

namespace Foam
{

//- Library-wide information of libpowderbenchGranular
struct powderbenchGranularLibrary
{
    //- Library version string
    static const char* const version;

    //- Debug switch "powderbenchGranular" (DebugSwitches in controlDict)
    static int debug;
};

} // End namespace Foam

#endif
