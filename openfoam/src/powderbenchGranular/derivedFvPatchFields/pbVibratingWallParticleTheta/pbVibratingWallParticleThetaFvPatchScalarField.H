/*---------------------------------------------------------------------------*\
    powderbench: Johnson-Jackson granular-temperature wall condition plus the
    wall-normal vibration energy flux of the reference paper (section 3.2,
    Eq 28-30). Derived from v1912's JohnsonJacksonParticleTheta (GPL v3,
    Copyright (C) 2014-2015 OpenFOAM Foundation).

Class
    Foam::pbVibratingWallParticleThetaFvPatchScalarField

Description
    Type name pbVibratingWallParticleTheta. Flux balance at the wall (n the
    outward normal, so kappa dTheta/dn is the energy flux INTO the bed):

        kappa dTheta/dn = K (ThetaRef - Theta_w) + Q0                     (1)

    The first term is stock JohnsonJacksonParticleTheta, unchanged:
        ThetaRef = (2/3) phi |U_w|^2 / (1 - e_w^2)
        K/kappa  = c = pi alpha g0 (1 - e_w^2) sqrt(3 Theta_P)/(4 kappa alphaMax)
    (production by slip minus collisional dissipation at the wall, Johnson &
    Jackson 1987). Q0 is the vibration flux, paper Eq 29-30:
        Q0    = (2/pi)^(1/2) 4 rho alpha g0 V_rms^2 (Theta_P + V_rms^2)^(1/2)
        V_rms = a omega/sqrt(2),  omega = 2 pi frequency.

    How Q0 enters the mixed condition: with snGrad = (Theta_w - Theta_P) Delta
    (Delta = patch deltaCoeffs), (1) divided by kappa reads
        (Theta_w - Theta_P) Delta = c (ThetaRef - Theta_w) + Q0/kappa
    so
        Theta_w = f ThetaRef + (1 - f) (Theta_P + (Q0/kappa)/Delta),
        f = c/(c + Delta),
    which is exactly OpenFOAM's mixed form with
        refValue = ThetaRef, valueFraction = f (both stock), refGrad = Q0/kappa.
    Restitution e_w = 1 (stock special case): no wall dissipation, c = 0,
    f = 0; stock then sets the production as a gradient, and Q0/kappa is
    added to that gradient (refValue = 0, valueFraction = 0).
    The paper's Eq 28 has production + Q0 and no wall dissipation: that is
    restitutionCoefficient 1 here (up to the stock's missing rho_p, below).
    With amplitude = 0 or frequency = 0 and dissipation stock, Q0 = 0 and
    refGrad is the stock one (0, or the e_w = 1 gradient + 0): the condition
    IS stock JohnsonJacksonParticleTheta, bit for bit.

    Dimensional check (see the .C file): Q0 [kg m^-3 m^2 s^-2 m s^-1] = W m^-2,
    the unit of kappa dTheta/dn since OpenFOAM's kappa includes rho
    [kg m^-1 s^-1]: refGrad = Q0/kappa is consistent. Stock c has no rho
    (units m^2/kg instead of 1/m): the stock Johnson-Jackson term is the
    published one divided by rho_p. 'dissipation stock' keeps that form
    (zero amplitude then reproduces stock); the default 'consistent' puts
    rho_p back (see Optional below).

    Entries (all required; FatalIOError naming keyword, patch and value):
        restitutionCoefficient  e_w in [0, 1]
        specularityCoefficient  phi in [0, 1]
        frequency               Hz,  >= 0
        amplitude               m,   >= 0
    Optional:
        dissipation             consistent (default) | stock
    dissipation consistent multiplies the Johnson-Jackson coefficients (c and,
    for e_w = 1, the production gradient) by rho_p, which makes c a 1/m and
    the wall term the published K = pi sqrt3 rho alpha g0 (1 - e_w^2)
    sqrt(Theta)/(4 alphaMax) against the same dynamic kappa that Q0 is divided
    by. Why it is the default: Q0 carries rho (Eq 29); without rho_p on the
    dissipation, the wall sink is rho_p (~3000-8500) times too weak against
    it and the wall Theta runs to the kinetic-theory cap (100 m2/s2), which
    is what the stock form gave in the vibrated bed (bed height did not
    depend on frequency). With it the wall balances at Theta_w ~ 8 V_rms^2
    for e_w = 0.9 (about 0.1 m2/s2 at 20 Hz, 1.25 mm). dissipation stock
    keeps v1912's expressions: with zero amplitude it reproduces
    JohnsonJacksonParticleTheta bit for bit (tested).

Usage
    vibratingFloor
    {
        type                    pbVibratingWallParticleTheta;
        restitutionCoefficient  0.2;
        specularityCoefficient  0.25;
        frequency               25;
        amplitude               1.25e-3;
        value                   uniform 1e-4;
    }
    Needs the kineticTheory RAS model on the particle phase (gs0, kappa) and
    libs ("libpowderbenchGranular.so") in controlDict. Writes refValue,
    refGradient and valueFraction too (for checking; they are recomputed
    every time step, not read back).

\*---------------------------------------------------------------------------*/

#ifndef pbVibratingWallParticleThetaFvPatchScalarField_H
#define pbVibratingWallParticleThetaFvPatchScalarField_H

#include "mixedFvPatchFields.H"

namespace Foam
{

class pbVibratingWallParticleThetaFvPatchScalarField
:
    public mixedFvPatchScalarField
{
    // Private data

        //- Particle-wall restitution coefficient
        scalar restitutionCoefficient_;

        //- Specularity coefficient
        scalar specularityCoefficient_;

        //- Vibration frequency [Hz]
        scalar frequency_;

        //- Vibration amplitude [m]
        scalar amplitude_;

        //- true: rho_p in the Johnson-Jackson coefficients (dimensionally
        //  consistent with OpenFOAM's dynamic kappa); false: stock v1912
        bool consistentDissipation_;


    // Private Member Functions

        //- The optional 'dissipation' entry: true for consistent
        static bool readDissipation
        (
            const dictionary& dict,
            const fvPatch& p,
            const word& fieldName
        );


public:

    //- Runtime type information
    TypeName("pbVibratingWallParticleTheta");


    // Static Member Functions

        //- RMS wall velocity, paper Eq 30: a omega/sqrt(2), omega = 2 pi f
        static scalar rmsWallVelocity(scalar frequency, scalar amplitude);

        //- Vibration energy flux into the bed [W/m^2], paper Eq 29
        static tmp<scalarField> vibrationEnergyFlux
        (
            const scalarField& rho,
            const scalarField& alpha,
            const scalarField& g0,
            const scalarField& Theta,
            scalar Vrms
        );


    // Constructors

        //- Construct from patch and internal field
        pbVibratingWallParticleThetaFvPatchScalarField
        (
            const fvPatch&,
            const DimensionedField<scalar, volMesh>&
        );

        //- Construct from patch, internal field and dictionary
        pbVibratingWallParticleThetaFvPatchScalarField
        (
            const fvPatch&,
            const DimensionedField<scalar, volMesh>&,
            const dictionary&
        );

        //- Construct by mapping onto a new patch
        pbVibratingWallParticleThetaFvPatchScalarField
        (
            const pbVibratingWallParticleThetaFvPatchScalarField&,
            const fvPatch&,
            const DimensionedField<scalar, volMesh>&,
            const fvPatchFieldMapper&
        );

        //- Construct as copy
        pbVibratingWallParticleThetaFvPatchScalarField
        (
            const pbVibratingWallParticleThetaFvPatchScalarField&
        );

        //- Construct and return a clone
        virtual tmp<fvPatchScalarField> clone() const
        {
            return tmp<fvPatchScalarField>
            (
                new pbVibratingWallParticleThetaFvPatchScalarField(*this)
            );
        }

        //- Construct as copy setting internal field reference
        pbVibratingWallParticleThetaFvPatchScalarField
        (
            const pbVibratingWallParticleThetaFvPatchScalarField&,
            const DimensionedField<scalar, volMesh>&
        );

        //- Construct and return a clone setting internal field reference
        virtual tmp<fvPatchScalarField> clone
        (
            const DimensionedField<scalar, volMesh>& iF
        ) const
        {
            return tmp<fvPatchScalarField>
            (
                new pbVibratingWallParticleThetaFvPatchScalarField(*this, iF)
            );
        }


    // Member functions

        //- Update the coefficients
        virtual void updateCoeffs();

        //- Write
        virtual void write(Ostream&) const;
};

} // End namespace Foam

#endif
