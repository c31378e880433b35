/*---------------------------------------------------------------------------*\
    powderbench: library information of libpowderbenchGranular.so (see the
    header).
\*---------------------------------------------------------------------------*/

#include "powderbenchGranular.H"
#include "defineDebugSwitch.H"

// Compile-time check of the include paths the sub-models use: the kinetic
// theory model and the two-phase system of twoPhaseEulerFoam v1912.
#include "kineticTheoryModel.H"
#include "twoPhaseSystem.H"

namespace Foam
{
    const char* const powderbenchGranularLibrary::version = "0.1.0-skeleton";

    defineDebugSwitchWithName
    (
        powderbenchGranularLibrary, "powderbenchGranular", 0
    );
    registerDebugSwitchWithName
    (
        powderbenchGranularLibrary, powderbenchGranularLibrary,
        "powderbenchGranular"
    );
}
