/*---------------------------------------------------------------------------*\
    powderbench calibration: the Sinclair-Jackson radial distribution with a
    g0prime that is the derivative of the g0 the solver uses.

Class
    Foam::kineticTheoryModels::radialModels::SinclairJacksonCapped

Description
    v1912's SinclairJackson caps alpha at alphaMinFriction in g0, so g0 is
    constant above it, but its g0prime returns the uncapped derivative at the
    cap there. The particle-pressure force pPrime grad(alpha) then carries
    more load than the pressure Lun's formula reports (in the 26 deg chute,
    the solver's integrated force holds the weight while p_k + p_f is 86% of
    it), and a closure on that pressure sees less than the load. Here g0 is
    SinclairJackson's and g0prime is zero above alphaMinFriction.

Usage
    constant/turbulenceProperties.particles: radialModel SinclairJacksonCapped;
    with libs ("libpbCappedRadial.so") in system/controlDict.

SourceFiles
    SinclairJacksonCappedRadial.C

\*---------------------------------------------------------------------------*/

#ifndef SinclairJacksonCappedRadial_H
#define SinclairJacksonCappedRadial_H

#include "SinclairJacksonRadial.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace radialModels
{

class SinclairJacksonCapped
:
    public SinclairJackson
{
public:

    TypeName("SinclairJacksonCapped");

    SinclairJacksonCapped(const dictionary& dict);

    virtual ~SinclairJacksonCapped() = default;

    //- The derivative of the capped g0: SinclairJackson's below
    //  alphaMinFriction, zero above it
    tmp<volScalarField> g0prime
    (
        const volScalarField& alpha,
        const dimensionedScalar& alphaMinFriction,
        const dimensionedScalar& alphaMax
    ) const;
};

} // End namespace radialModels
} // End namespace kineticTheoryModels
} // End namespace Foam

#endif
