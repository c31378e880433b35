/*---------------------------------------------------------------------------*\
    powderbench calibration: SinclairJackson with a consistent g0prime (see the
    header).
\*---------------------------------------------------------------------------*/

#include "SinclairJacksonCappedRadial.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace radialModels
{
    defineTypeNameAndDebug(SinclairJacksonCapped, 0);
    addToRunTimeSelectionTable(radialModel, SinclairJacksonCapped, dictionary);
}
}
}


Foam::kineticTheoryModels::radialModels::SinclairJacksonCapped::SinclairJacksonCapped
(
    const dictionary& dict
)
:
    SinclairJackson(dict)
{
    Info<< "    " << typeName << ": g0prime = 0 above alphaMinFriction" << endl;
}


Foam::tmp<Foam::volScalarField>
Foam::kineticTheoryModels::radialModels::SinclairJacksonCapped::g0prime
(
    const volScalarField& alpha,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax
) const
{
    // pos0(alphaMinFriction - alpha): 1 below the cap (and at it), 0 above
    return
        SinclairJackson::g0prime(alpha, alphaMinFriction, alphaMax)
       *pos0(alphaMinFriction - alpha);
}
