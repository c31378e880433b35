/*---------------------------------------------------------------------------*\
Class
    Foam::kineticTheoryModels::frictionalStressModels::muITotalPressure

Description
    The engine's mu(I) closure (muI) on the whole particle pressure: Lun's kinetic
    pressure alpha Theta (1 + 2 (1 + e) alpha g0) added to the frictional one, in the
    inertial number and in the yield stress, and the kinetic-theory viscosity already
    in nut taken off, so that where the layer yields the total shear stress is
    mu(I) (p_f + p_k) and elsewhere the kinetic theory's alone:

        nuFric = max(mu(I_t) (p_f + p_k)/|gamma| - nu_KT, 0),
        I_t = |gamma| d / sqrt(p_f + p_k)        (pressures per unit solid density)

    The calibration chutes' check of the hypothesis that the fitted mu(I), which the
    DEM measured on the whole normal stress, acts on too small a pressure in the engine's
    closure (README, "calibration"). Coefficients: the muI ones (muICoeffs).

SourceFiles
    muITotalPressureFrictionalStress.C
\*---------------------------------------------------------------------------*/

#ifndef muITotalPressureFrictionalStress_H
#define muITotalPressureFrictionalStress_H

#include "muIFrictionalStress.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{

class muITotalPressure
:
    public muI
{
public:

    TypeName("muITotalPressure");

    muITotalPressure(const dictionary& dict);

    virtual ~muITotalPressure() = default;

    virtual tmp<volScalarField> nu
    (
        const phaseModel& phase,
        const dimensionedScalar& alphaMinFriction,
        const dimensionedScalar& alphaMax,
        const volScalarField& pf,
        const volSymmTensorField& D
    ) const;
};

} // End namespace frictionalStressModels
} // End namespace kineticTheoryModels
} // End namespace Foam

#endif
