/*---------------------------------------------------------------------------*\
    powderbench: the along-slope part of gravity on one phase of a periodic
    inclined layer (the calibration chute, powderbench/calibration/continuum_chute.py).

Class
    Foam::fv::pbSlopeForce

Description
    Adds rho*a to the momentum equation of the named velocity field, with a the
    constant acceleration `acceleration` (m/s2). For a phase's equation (the
    alpha-rho form twoPhaseEulerFoam calls) rho is alpha*rho of the phase.

    Why not gravity: OpenFOAM's p_rgh = p - rho g.r is not periodic along a
    slope, and a cyclic layer under tilted g stands still (its pressure then
    balances its weight along the slope). The mesh keeps the normal part of g;
    this source adds the along-slope part to the particles.

Usage (constant/fvOptions)
    slopeForce
    {
        type            pbSlopeForce;
        selectionMode   all;
        fields          (U.particles);
        acceleration    (4.3 0 0);
    }

SourceFiles
    pbSlopeForce.C
\*---------------------------------------------------------------------------*/

#ifndef pbSlopeForce_H
#define pbSlopeForce_H

#include "cellSetOption.H"

namespace Foam
{
namespace fv
{

class pbSlopeForce
:
    public cellSetOption
{
    // Private data

        //- the along-slope acceleration, m/s2
        vector acceleration_;

public:

    TypeName("pbSlopeForce");

    pbSlopeForce
    (
        const word& sourceName,
        const word& modelType,
        const dictionary& dict,
        const fvMesh& mesh
    );

    pbSlopeForce(const pbSlopeForce&) = delete;
    void operator=(const pbSlopeForce&) = delete;

    virtual ~pbSlopeForce() = default;

    //- refused: the source needs a density (alpha*rho of a phase)
    virtual void addSup(fvMatrix<vector>& eqn, const label fieldi);

    //- rho a per unit volume (alpha*rho for a phase)
    virtual void addSup
    (
        const volScalarField& rho,
        fvMatrix<vector>& eqn,
        const label fieldi
    );

    virtual bool read(const dictionary& dict);
};

} // End namespace fv
} // End namespace Foam

#endif
