/*---------------------------------------------------------------------------*\
    powderbench: corrected copy of OpenFOAM v1912's JohnsonJacksonParticleSlip
    (applications/solvers/multiphase/twoPhaseEulerFoam/
     phaseCompressibleTurbulenceModels/kineticTheoryModels/
     derivedFvPatchFields/JohnsonJacksonParticleSlip, GPL v3,
     Copyright (C) 2014-2016 OpenFOAM Foundation).

Class
    Foam::pbJohnsonJacksonParticleSlipFvPatchVectorField

Description
    Johnson-Jackson (1987) partial-slip condition for the particle velocity
    at a wall at rest. Without wallFrictionAngle, the stock slip:
        c = pi alpha g0 phi sqrt(3 Theta)/(6 (nut - nuFric) alphaMax),
        valueFraction = c/(c + deltaCoeffs);
    with it, the Coulomb part N_f tan(delta) of the wall stress balance too,
    solved for the slip speed (N = p_f/rho of the case's frictional model):
        |u_w| = max(nut Delta |u_P| - N tan(delta), 0)/(nut Delta + k),
        valueFraction = 1 - |u_w|/|u_P|.
    Unlike stock, refValue is zero in every constructor and after mapping.
    Entries: specularityCoefficient phi in (0, 1] (required);
    wallFrictionAngle delta [deg] in [0, 90) (optional).
    Derivation and the stock defect: openfoam/README.md.

Usage
    walls
    {
        type                    pbJohnsonJacksonParticleSlip;
        specularityCoefficient  0.25;
        wallFrictionAngle       22;     // optional
        value                   uniform (0 0 0);
    }
    Needs the kineticTheory RAS model on the particle phase (gs0, nut,
    nuFric, Theta) and libs ("libpowderbenchGranular.so") in controlDict.

SourceFiles
    pbJohnsonJacksonParticleSlipFvPatchVectorField.C

\*---------------------------------------------------------------------------*/

#ifndef pbJohnsonJacksonParticleSlipFvPatchVectorField_H
#define pbJohnsonJacksonParticleSlipFvPatchVectorField_H

#include "partialSlipFvPatchFields.H"
#include "frictionalStressModel.H"
#include "phaseModel.H"

namespace Foam
{

class pbJohnsonJacksonParticleSlipFvPatchVectorField
:
    public partialSlipFvPatchVectorField
{
    // Private data

        //- Specularity coefficient, in (0, 1]
        scalar specularityCoefficient_;

        //- Wall friction angle [deg], in [0, 90); < 0: no Coulomb part
        scalar wallFrictionAngle_;

        //- The frictional stress model that gives N_f at the wall, built
        //  from the case's kineticTheoryCoeffs on first use
        mutable autoPtr<kineticTheoryModels::frictionalStressModel>
            frictionModel_;


    // Private Member Functions

        //- The wall is at rest: zero the reference value of the base
        void zeroRefValue();

        //- Frictional pressure p_f [Pa] on this patch
        tmp<scalarField> wallFrictionalPressure
        (
            const phaseModel& phase,
            const dimensionedScalar& alphaMax
        ) const;


public:

    //- Runtime type information
    TypeName("pbJohnsonJacksonParticleSlip");


    // Constructors

        //- Construct from patch and internal field
        pbJohnsonJacksonParticleSlipFvPatchVectorField
        (
            const fvPatch&,
            const DimensionedField<vector, volMesh>&
        );

        //- Construct from patch, internal field and dictionary
        pbJohnsonJacksonParticleSlipFvPatchVectorField
        (
            const fvPatch&,
            const DimensionedField<vector, volMesh>&,
            const dictionary&
        );

        //- Construct by mapping onto a new patch
        pbJohnsonJacksonParticleSlipFvPatchVectorField
        (
            const pbJohnsonJacksonParticleSlipFvPatchVectorField&,
            const fvPatch&,
            const DimensionedField<vector, volMesh>&,
            const fvPatchFieldMapper&
        );

        //- Construct as copy
        pbJohnsonJacksonParticleSlipFvPatchVectorField
        (
            const pbJohnsonJacksonParticleSlipFvPatchVectorField&
        );

        //- Construct and return a clone
        virtual tmp<fvPatchVectorField> clone() const
        {
            return tmp<fvPatchVectorField>
            (
                new pbJohnsonJacksonParticleSlipFvPatchVectorField(*this)
            );
        }

        //- Construct as copy setting internal field reference
        pbJohnsonJacksonParticleSlipFvPatchVectorField
        (
            const pbJohnsonJacksonParticleSlipFvPatchVectorField&,
            const DimensionedField<vector, volMesh>&
        );

        //- Construct and return a clone setting internal field reference
        virtual tmp<fvPatchVectorField> clone
        (
            const DimensionedField<vector, volMesh>& iF
        ) const
        {
            return tmp<fvPatchVectorField>
            (
                new pbJohnsonJacksonParticleSlipFvPatchVectorField(*this, iF)
            );
        }


    // Member functions

        //- Map (and resize as needed) from self given a mapping object
        virtual void autoMap(const fvPatchFieldMapper&);

        //- Reverse map the given fvPatchField onto this fvPatchField
        virtual void rmap(const fvPatchVectorField&, const labelList&);

        //- Update the coefficients
        virtual void updateCoeffs();

        //- Write
        virtual void write(Ostream&) const;
};

} // End namespace Foam

#endif
