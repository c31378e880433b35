/*---------------------------------------------------------------------------*\
    powderbench: cohesive pressure and viscosity (paper Eq 25-27, section
    3.1.1) for twoPhaseEulerFoam v1912's kineticTheory model.

Class
    Foam::kineticTheoryModels::frictionalStressModels::cohesive

Description
    A frictionalStressModel that wraps another (any selectable model) and
    adds cohesion to it:
        p_c  = C0 6 sqrt(2) F_ip sqrt(Theta)/(u_t d) |grad alpha|     (Eq 25)
        nu_c = alpha C0 sqrt(2) pi F_ip |grad alpha|/(u_t (1 - alpha) rho_s)
                                             (Eq 26, dimensionally corrected)
    with u_t of Eq 27 (terminalVelocity.H). p_c is added to the wrapped
    frictional pressure where alpha > alphaMinFriction, nu_c to its
    viscosity everywhere; dp_f/dalpha is the wrapped model's. Writes
    pCohesive.<phase> [Pa] and nuCohesive.<phase> [m2/s].
    Entries: C0 >= 0 [-]; Fip >= 0 [N]; the wrapped model and its Coeffs.
    Derivation and departures from Eq 26: openfoam/README.md.

Usage (in kineticTheoryCoeffs)
    frictionalStressModel cohesive;
    cohesiveCoeffs
    {
        frictionalStressModel JohnsonJacksonSchaeffer;  // the wrapped model
        JohnsonJacksonSchaefferCoeffs { Fr 0.05; eta 2; p 5; phi 28.5;
                                        alphaDeltaMin 0.05; }
        C0  7.5;      // calibration factor (paper: 7.5 for AlSi10Mg)
        Fip 1.1e-8;   // inter-particle cohesive force [N]
    }

SourceFiles
    cohesiveFrictionalStress.C
    terminalVelocity.C

\*---------------------------------------------------------------------------*/

#ifndef powderbenchCohesiveFrictionalStress_H
#define powderbenchCohesiveFrictionalStress_H

#include "frictionalStressModel.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{

class cohesive
:
    public frictionalStressModel
{
    // Private data

        //- cohesiveCoeffs (the wrapped model keeps a reference to it)
        dictionary coeffDict_;

        //- The wrapped frictional stress model
        autoPtr<frictionalStressModel> frictionModel_;

        //- Calibration factor C0 [-]
        scalar C0_;

        //- Inter-particle cohesive force F_ip [N]
        dimensionedScalar Fip_;

        //- Written diagnostics, created on first use (the mesh is not known
        //  at construction)
        mutable autoPtr<volScalarField> pCohesive_;
        mutable autoPtr<volScalarField> nuCohesive_;


    // Private Member Functions

        void readCoeffs();

        //- C0 6 sqrt(2) F_ip |grad alpha|/(u_t d) [kg/m2/s]: the common
        //  factor of p_c (times sqrt(Theta)) and mu_c (times
        //  d pi/(6 (1 - alpha)))
        tmp<volScalarField> cohesiveModulus(const phaseModel& phase) const;

        //- Cohesive pressure p_c [Pa], Eq 25, where alpha > alphaMinFriction
        tmp<volScalarField> cohesivePressure
        (
            const phaseModel& phase,
            const dimensionedScalar& alphaMinFriction
        ) const;

        //- Kinematic cohesive viscosity nu_c [m2/s], Eq 26 (corrected)
        tmp<volScalarField> cohesiveViscosity
        (
            const phaseModel& phase,
            const dimensionedScalar& alphaMax
        ) const;

        //- Store a copy of field in the named, written diagnostic
        void store
        (
            autoPtr<volScalarField>& diagnostic,
            const word& name,
            const phaseModel& phase,
            const volScalarField& field
        ) const;


public:

    //- Runtime type information
    TypeName("cohesive");


    // Constructors

        cohesive(const dictionary& dict);


    //- Destructor
    virtual ~cohesive() = default;


    // Member Functions

        //- Wrapped p_f + p_c [Pa]
        virtual tmp<volScalarField> frictionalPressure
        (
            const phaseModel& phase,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax
        ) const;

        //- Wrapped model's dp_f/dalpha (p_c adds none)
        virtual tmp<volScalarField> frictionalPressurePrime
        (
            const phaseModel& phase,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax
        ) const;

        //- Wrapped nu (of the kinematic pressure pf, which includes p_c)
        //  + nu_c
        virtual tmp<volScalarField> nu
        (
            const phaseModel& phase,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax,
            const volScalarField& pf,
            const volSymmTensorField& D
        ) const;

        virtual bool read();
};


} // End namespace frictionalStressModels
} // End namespace kineticTheoryModels
} // End namespace Foam

#endif
