/*---------------------------------------------------------------------------*\
    powderbench: Srivastava-Sundaresan frictional stress for twoPhaseEulerFoam
    v1912's kineticTheory model (paper Eq 32, section 3.2.4).

Class
    Foam::kineticTheoryModels::frictionalStressModels::SrivastavaSundaresan

Description
    Frictional pressure p_f and dp_f/dalpha: Johnson-Jackson-Schaeffer (paper
    Eq 19), delegated to OpenFOAM's JohnsonJacksonSchaeffer. Frictional
    viscosity (Srivastava & Sundaresan 2003, Powder Technol. 129, 72-85,
    "combined form"; paper Eq 32 with the 1/2 of Eq 20):
        nu_f = 0.5 (p_f/rho) sin(phi)/sqrt(J2 + Theta/(2 d^2)),  J2 = S:S/2,
    equal to the stock Schaeffer nu at Theta = 0. Theta is Theta.<phase>
    of kineticTheory, d is phase.d().
    Entries: Fr, eta, p >= 0; phi [deg] in [0, 90]; alphaDeltaMin > 0.
    Departures from the printed Eq 19 and 32: openfoam/README.md.

Usage (in kineticTheoryCoeffs)
    frictionalStressModel SrivastavaSundaresan;
    SrivastavaSundaresanCoeffs
    {
        Fr 0.05; eta 2; p 5; phi 28.5; alphaDeltaMin 0.05;  // phi in degrees
    }

SourceFiles
    SrivastavaSundaresanFrictionalStress.C

\*---------------------------------------------------------------------------*/

#ifndef powderbenchSrivastavaSundaresan_H
#define powderbenchSrivastavaSundaresan_H

#include "frictionalStressModel.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{

class SrivastavaSundaresan
:
    public frictionalStressModel
{
    // Private data

        //- SrivastavaSundaresanCoeffs (re-read by read())
        dictionary coeffDict_;

        //- Friction angle [rad] and its sine
        scalar phi_;
        scalar sinPhi_;

        //- Dictionary of the delegated JohnsonJacksonSchaeffer pressure
        //  model (must outlive it: the model keeps a reference)
        dictionary pressureDict_;

        //- OpenFOAM's JohnsonJacksonSchaeffer, used for p_f and dp_f/dalpha
        autoPtr<frictionalStressModel> pressureModel_;


    // Private Member Functions

        //- Read and check the coefficients, (re)build pressureDict_
        void readCoeffs();


public:

    //- Runtime type information
    TypeName("SrivastavaSundaresan");


    // Constructors

        SrivastavaSundaresan(const dictionary& dict);


    //- Destructor
    virtual ~SrivastavaSundaresan() = default;


    // Member Functions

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

        //- Kinematic frictional viscosity; pf is the kinematic pressure
        //  p_f/rho, as kineticTheoryModel passes it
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
