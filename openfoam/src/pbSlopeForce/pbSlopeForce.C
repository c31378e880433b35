#include "pbSlopeForce.H"
#include "fvMatrices.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace fv
{
    defineTypeNameAndDebug(pbSlopeForce, 0);
    addToRunTimeSelectionTable(option, pbSlopeForce, dictionary);
}
}


Foam::fv::pbSlopeForce::pbSlopeForce
(
    const word& sourceName,
    const word& modelType,
    const dictionary& dict,
    const fvMesh& mesh
)
:
    cellSetOption(sourceName, modelType, dict, mesh),
    acceleration_(Zero)
{
    read(dict);
}


void Foam::fv::pbSlopeForce::addSup(fvMatrix<vector>& eqn, const label fieldi)
{
    FatalErrorInFunction
        << "pbSlopeForce acts on a phase's momentum equation (the alpha*rho form), "
        << "not on an incompressible one: field " << fieldNames_[fieldi]
        << exit(FatalError);
}


void Foam::fv::pbSlopeForce::addSup
(
    const volScalarField& rho,
    fvMatrix<vector>& eqn,
    const label fieldi
)
{
    const dimensionedVector a("a", dimAcceleration, acceleration_);
    eqn += rho()*a;
}


bool Foam::fv::pbSlopeForce::read(const dictionary& dict)
{
    if (cellSetOption::read(dict))
    {
        coeffs_.readEntry("fields", fieldNames_);
        applied_.setSize(fieldNames_.size(), false);
        coeffs_.readEntry("acceleration", acceleration_);
        return true;
    }
    return false;
}
