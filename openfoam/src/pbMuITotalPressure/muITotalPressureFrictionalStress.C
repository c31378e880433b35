/*---------------------------------------------------------------------------*\
    powderbench calibration: mu(I) on the whole particle pressure (see the header).
\*---------------------------------------------------------------------------*/

#include "muITotalPressureFrictionalStress.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{
    defineTypeNameAndDebug(muITotalPressure, 0);
    addToRunTimeSelectionTable(frictionalStressModel, muITotalPressure, dictionary);
}
}
}


Foam::kineticTheoryModels::frictionalStressModels::muITotalPressure::muITotalPressure
(
    const dictionary& dict
)
:
    muI(dict)
{
    Info<< "    " << typeName << ": mu(I) on the frictional plus Lun's kinetic pressure"
        << ", less the kinetic-theory viscosity" << endl;
}


Foam::tmp<Foam::volScalarField>
Foam::kineticTheoryModels::frictionalStressModels::muITotalPressure::nu
(
    const phaseModel& phase,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax,
    const volScalarField& pf,
    const volSymmTensorField& D
) const
{
    const fvMesh& mesh = phase.mesh();
    const volScalarField& alpha = phase;
    // the kinetic theory's own fields: kineticTheoryModel::correct() has just set Theta,
    // gs0 and nut (the kinetic-theory viscosity, before the frictional part is added)
    const volScalarField& Theta =
        mesh.lookupObject<volScalarField>(IOobject::groupName("Theta", phase.name()));
    const volScalarField& g0 =
        mesh.lookupObject<volScalarField>(IOobject::groupName("gs0", phase.name()));
    const volScalarField& nutKT =
        mesh.lookupObject<volScalarField>(IOobject::groupName("nut", phase.name()));
    const scalar e = dict_.get<scalar>("e");

    // pf arrives per unit solid density (kineticTheoryModel passes pf/rho): so is pk
    const volScalarField pk(alpha*Theta*(1.0 + 2.0*(1.0 + e)*alpha*g0));

    tmp<volScalarField> tnu(muI::nu(phase, alphaMinFriction, alphaMax, pf + pk, D));
    volScalarField& nuf = tnu.ref();
    nuf = max(nuf - nutKT, dimensionedScalar(dimViscosity, Zero));
    return tnu;
}


// ************************************************************************* //
