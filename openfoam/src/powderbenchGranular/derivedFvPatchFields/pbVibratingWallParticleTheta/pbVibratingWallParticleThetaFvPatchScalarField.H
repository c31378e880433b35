/*---------------------------------------------------------------------------*\
    powderbench: Johnson-Jackson granular-temperature wall condition plus the
    wall-normal vibration energy flux of the reference paper (section 3.2,
    Eq 28-30). Derived from v1912's JohnsonJacksonParticleTheta (GPL v3,
    Copyright (C) 2014-2015 OpenFOAM Foundation).

Class
    Foam::pbVibratingWallParticleThetaFvPatchScalarField

Description
    Mixed condition for Theta from the wall flux balance (n outward):
        kappa dTheta/dn = K (ThetaRef - Theta_w) + Q0,
        ThetaRef = (2/3) phi |U_w|^2/(1 - e_w^2)     (stock Johnson-Jackson)
        Q0    = (2/pi)^(1/2) 4 rho alpha g0 V_rms^2 (Theta_P + V_rms^2)^(1/2)
                                                                   (Eq 29)
        V_rms = a omega/sqrt(2),  omega = 2 pi frequency           (Eq 30)
    i.e. refValue = ThetaRef, valueFraction = c/(c + deltaCoeffs) as stock,
    refGrad = Q0/kappa. Zero amplitude or frequency with dissipation stock
    is JohnsonJacksonParticleTheta.
    Entries (required): restitutionCoefficient e_w in [0, 1];
    specularityCoefficient phi in [0, 1]; frequency [Hz] >= 0;
    amplitude [m] >= 0. Optional: dissipation consistent (default: K with
    rho_p) | stock (v1912's K without rho_p); schedule ((start end frequency
    amplitude) ...) [s s Hz m]: the wall vibrates only within the windows
    [start, end), at each window's own frequency and amplitude, and is still
    outside them (frequency and amplitude then are unused; a part's program).
    Derivation, dimensions and measured behaviour: openfoam/README.md.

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
    libs ("libpowderbenchGranular.so") in controlDict.

SourceFiles
    pbVibratingWallParticleThetaFvPatchScalarField.C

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

        //- Optional windows (start end frequency amplitude) [s s Hz m]
        List<scalarList> schedule_;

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

        //- V_rms of this wall at time t (its schedule's window, if any)
        scalar rmsWallVelocityAt(scalar t) const;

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
