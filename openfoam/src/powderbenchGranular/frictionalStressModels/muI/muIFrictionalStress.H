/*---------------------------------------------------------------------------*\
    powderbench: mu(I) frictional stress for twoPhaseEulerFoam v1912's
    kineticTheory model, in the partially regularised form of Barker & Gray
    (2017, J. Fluid Mech. 828, 5-32).

Class
    Foam::kineticTheoryModels::frictionalStressModels::muI

Description
    Frictional pressure p_f and dp_f/dalpha: OpenFOAM's JohnsonJacksonSchaeffer
    (delegated). Frictional viscosity: shear stress mu(I) p_f (Jop, Forterre &
    Pouliquen 2006), I = |gamma| d/sqrt(p_f/rho_s),
        mu(I) = (muS I0 + mu2 I + muInf I^2)/(I0 + I),
        nu_f  = mu(I) (p_f/rho)/|gamma|,
    and below the well-posedness bound I_N1 (regularised true)
        mu(I) = sqrt(alphaReg/ln(A/I))   (Barker & Gray 2017, Eq 6.4).
    Entries: muS, mu2, I0 > 0 with mu2 > muS; muInf >= 0 (default 0);
    regularised (default true); alphaReg > 0 (default 1.9); Fr, eta, p,
    phi [deg], alphaDeltaMin >= 0 as JohnsonJacksonSchaeffer.
    Derivation: openfoam/README.md.

Usage (in kineticTheoryCoeffs)
    frictionalStressModel muI;
    muICoeffs
    {
        Fr 0.05; eta 2; p 5; phi 28.5; alphaDeltaMin 0.05;  // p_f (JJS)
        muS 0.382; mu2 0.643; I0 0.279;     // Jop et al. 2006, glass beads
        muInf 0;                            // optional, default 0
        regularised true; alphaReg 1.9;     // optional, these defaults
    }

SourceFiles
    muIFrictionalStress.C

\*---------------------------------------------------------------------------*/

#ifndef powderbenchMuI_H
#define powderbenchMuI_H

#include "frictionalStressModel.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{

class muI
:
    public frictionalStressModel
{
    // Private data

        dictionary coeffDict_;

        //- mu(I) = (muS I0 + mu2 I + muInf I^2)/(I0 + I)
        scalar muS_;
        scalar mu2_;
        scalar I0_;
        scalar muInf_;

        //- Barker & Gray's branch below IN1: mu = sqrt(alphaReg/ln(A/I))
        bool regularised_;
        scalar alphaReg_;
        scalar IN1_;
        scalar A_;

        dictionary pressureDict_;
        autoPtr<frictionalStressModel> pressureModel_;


    // Private Member Functions

        void readCoeffs();

        //- Jop et al.'s mu(I) (with muInf), unregularised
        scalar muJop(const scalar I) const;

        //- The friction coefficient at inertial number I >= 0
        scalar mu(const scalar I) const;

        //- Kinematic viscosity mu(I) pf/gamma for shear rate gamma
        scalar nu(const scalar pf, const scalar gamma, const scalar d) const;


public:

    TypeName("muI");

    muI(const dictionary& dict);

    virtual ~muI() = default;

    //- Lower well-posedness bound IN1 and the regularised branch's A
    scalar IN1() const { return IN1_; }
    scalar A() const { return A_; }

    virtual tmp<volScalarField> frictionalPressure
    (
        const phaseModel& phase,
        const dimensionedScalar& alphaMinFriction,
        const dimensionedScalar& alphaMax
    ) const;

    virtual tmp<volScalarField> frictionalPressurePrime
    (
        const phaseModel& phase,
        const dimensionedScalar& alphaMinFriction,
        const dimensionedScalar& alphaMax
    ) const;

    //- pf is the kinematic pressure p_f/rho, as kineticTheoryModel passes it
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
