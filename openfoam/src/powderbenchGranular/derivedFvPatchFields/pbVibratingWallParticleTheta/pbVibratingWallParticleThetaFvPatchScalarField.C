/*---------------------------------------------------------------------------*\
    powderbench: Johnson-Jackson Theta wall condition + vibration flux Q0
    (paper Eq 28-30). Derivation of how Q0 enters the mixed condition:
    openfoam/README.md. GPL v3, derived from v1912's JohnsonJacksonParticleTheta,
    Copyright (C) 2014-2015 OpenFOAM Foundation.
\*---------------------------------------------------------------------------*/

#include "pbVibratingWallParticleThetaFvPatchScalarField.H"
#include "pbWallCoefficients.H"
#include "addToRunTimeSelectionTable.H"
#include "twoPhaseSystem.H"

namespace Foam
{
    makePatchTypeField
    (
        fvPatchScalarField,
        pbVibratingWallParticleThetaFvPatchScalarField
    );

    // Floor of the conductivity in refGrad = Q0/kappa. kappa (dynamic,
    // ~ rho d sqrt(Theta)) vanishes only where the wall Theta is exactly 0
    // (e.g. a case started with Theta = 0): there the floor only prevents
    // the division by zero; the over-large wall value is capped by the
    // kineticTheory model (Theta <= 100) and from the next step kappa > 0
    // gives the exact flux again. Same magnitude as stock's floor (SMALL) on
    // 4 kappa alphaMax. Start cases with Theta > 0 to avoid it altogether.
    static const scalar kappaSmall = SMALL;
}


// * * * * * * * * * * * * * * Static Member Functions * * * * * * * * * * * //

Foam::scalar
Foam::pbVibratingWallParticleThetaFvPatchScalarField::rmsWallVelocity
(
    const scalar frequency,
    const scalar amplitude
)
{
    // Paper Eq 30, V_rms = a omega / sqrt(2): the RMS of the sinusoidal wall
    // velocity a omega cos(omega t). frequency is in Hz, so omega = 2 pi f.
    const scalar omega = constant::mathematical::twoPi*frequency;
    return amplitude*omega/sqrt(2.0);
}


Foam::tmp<Foam::scalarField>
Foam::pbVibratingWallParticleThetaFvPatchScalarField::vibrationEnergyFlux
(
    const scalarField& rho,
    const scalarField& alpha,
    const scalarField& g0,
    const scalarField& Theta,
    const scalar Vrms
)
{
    // Paper Eq 29 (form of Viswanathan, from Richman's randomly fluctuating
    // boundary with only the wall-normal component kept):
    //     Q0 = (2/pi)^(1/2) 4 rho alpha g0 V_rms^2 (Theta + V_rms^2)^(1/2)
    // Implemented as printed: Richman's and Viswanathan's texts could not
    // be consulted to check the prefactor.
    // Units: kg m^-3 * m^2 s^-2 * m s^-1 = W m^-2, the unit of the wall
    // energy flux kappa dTheta/dn with OpenFOAM's dynamic kappa (the
    // Gidaspow/Syamlal/HrenyaSinclair conductivities carry rho):
    // dimensionally consistent as printed, with Theta and V_rms^2 both in
    // m^2/s^2. max(alpha, 0), max(Theta, 0): alpha can undershoot zero
    // slightly; a negative alpha would turn the source into a sink.
    const scalar Vrms2 = sqr(Vrms);

    return
        sqrt(2.0/constant::mathematical::pi)*4.0
       *rho*max(alpha, scalar(0))*g0
       *Vrms2*sqrt(max(Theta, scalar(0)) + Vrms2);
}


Foam::scalar
Foam::pbVibratingWallParticleThetaFvPatchScalarField::rmsWallVelocityAt
(
    const scalar t
) const
{
    if (schedule_.empty())
    {
        return rmsWallVelocity(frequency_, amplitude_);
    }
    // A window owns [start, end); a time within a rounding of its end (the
    // solver lands on it) belongs to what follows.
    forAll(schedule_, k)
    {
        const scalarList& w = schedule_[k];
        const scalar tol = 1e-9*max(mag(w[1]), 1.0);
        if (t >= w[0] - tol && t < w[1] - tol)
        {
            return rmsWallVelocity(w[2], w[3]);
        }
    }
    return 0;
}


bool Foam::pbVibratingWallParticleThetaFvPatchScalarField::readDissipation
(
    const dictionary& dict,
    const fvPatch& p,
    const word& fieldName
)
{
    const word mode(dict.getOrDefault<word>("dissipation", "consistent"));
    if (mode != "consistent" && mode != "stock")
    {
        FatalIOErrorInFunction(dict)
            << "Keyword 'dissipation' on patch " << p.name() << " of field "
            << fieldName << " has value " << mode
            << ", allowed: consistent (rho_p in the Johnson-Jackson"
            << " coefficients, default) or stock (v1912's form)"
            << exit(FatalIOError);
    }
    return mode == "consistent";
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::pbVibratingWallParticleThetaFvPatchScalarField::
pbVibratingWallParticleThetaFvPatchScalarField
(
    const fvPatch& p,
    const DimensionedField<scalar, volMesh>& iF
)
:
    mixedFvPatchScalarField(p, iF),
    restitutionCoefficient_(0),
    specularityCoefficient_(0),
    frequency_(0),
    amplitude_(0),
    consistentDissipation_(true)
{
    // mixed(p, iF) leaves the coefficients uninitialised (the same defect as
    // the stock slip condition); updateCoeffs overwrites all three before
    // any use, but start from a defined zero-gradient state anyway.
    refValue() = 0;
    refGrad() = 0;
    valueFraction() = 0;
}


Foam::pbVibratingWallParticleThetaFvPatchScalarField::
pbVibratingWallParticleThetaFvPatchScalarField
(
    const pbVibratingWallParticleThetaFvPatchScalarField& ptf,
    const fvPatch& p,
    const DimensionedField<scalar, volMesh>& iF,
    const fvPatchFieldMapper& mapper
)
:
    mixedFvPatchScalarField(ptf, p, iF, mapper),
    restitutionCoefficient_(ptf.restitutionCoefficient_),
    specularityCoefficient_(ptf.specularityCoefficient_),
    frequency_(ptf.frequency_),
    amplitude_(ptf.amplitude_),
    schedule_(ptf.schedule_),
    consistentDissipation_(ptf.consistentDissipation_)
{}


Foam::pbVibratingWallParticleThetaFvPatchScalarField::
pbVibratingWallParticleThetaFvPatchScalarField
(
    const fvPatch& p,
    const DimensionedField<scalar, volMesh>& iF,
    const dictionary& dict
)
:
    mixedFvPatchScalarField(p, iF),
    restitutionCoefficient_
    (
        readWallCoefficient
        (
            dict, "restitutionCoefficient", p, iF.name(), 0, true, 1
        )
    ),
    specularityCoefficient_
    (
        readWallCoefficient
        (
            dict, "specularityCoefficient", p, iF.name(), 0, true, 1
        )
    ),
    frequency_
    (
        readWallCoefficient(dict, "frequency", p, iF.name(), 0, true, GREAT)
    ),
    amplitude_
    (
        readWallCoefficient(dict, "amplitude", p, iF.name(), 0, true, GREAT)
    ),
    schedule_
    (
        dict.getOrDefault<List<scalarList>>
        (
            "schedule", List<scalarList>()
        )
    ),
    consistentDissipation_(readDissipation(dict, p, iF.name()))
{
    forAll(schedule_, k)
    {
        const scalarList& w = schedule_[k];
        // Written so that NaN is refused too
        if (w.size() != 4 || !(w[1] > w[0]) || !(w[2] >= 0) || !(w[3] >= 0))
        {
            FatalIOErrorInFunction(dict)
                << "Keyword 'schedule' on patch " << p.name() << " of field "
                << iF.name() << ": window " << k << " = " << w
                << " needs (start end frequency amplitude) with end > start [s],"
                << " frequency >= 0 [Hz] and amplitude >= 0 [m]"
                << exit(FatalIOError);
        }
    }

    refValue() = 0;
    refGrad() = 0;
    valueFraction() = 0;

    fvPatchScalarField::operator=
    (
        scalarField("value", dict, p.size())
    );
}


Foam::pbVibratingWallParticleThetaFvPatchScalarField::
pbVibratingWallParticleThetaFvPatchScalarField
(
    const pbVibratingWallParticleThetaFvPatchScalarField& ptf
)
:
    mixedFvPatchScalarField(ptf),
    restitutionCoefficient_(ptf.restitutionCoefficient_),
    specularityCoefficient_(ptf.specularityCoefficient_),
    frequency_(ptf.frequency_),
    amplitude_(ptf.amplitude_),
    schedule_(ptf.schedule_),
    consistentDissipation_(ptf.consistentDissipation_)
{}


Foam::pbVibratingWallParticleThetaFvPatchScalarField::
pbVibratingWallParticleThetaFvPatchScalarField
(
    const pbVibratingWallParticleThetaFvPatchScalarField& ptf,
    const DimensionedField<scalar, volMesh>& iF
)
:
    mixedFvPatchScalarField(ptf, iF),
    restitutionCoefficient_(ptf.restitutionCoefficient_),
    specularityCoefficient_(ptf.specularityCoefficient_),
    frequency_(ptf.frequency_),
    amplitude_(ptf.amplitude_),
    schedule_(ptf.schedule_),
    consistentDissipation_(ptf.consistentDissipation_)
{}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::pbVibratingWallParticleThetaFvPatchScalarField::updateCoeffs()
{
    if (updated())
    {
        return;
    }

    const twoPhaseSystem& fluid =
        db().lookupObject<twoPhaseSystem>("phaseProperties");

    const phaseModel& phased
    (
        fluid.phase1().name() == internalField().group()
      ? fluid.phase1()
      : fluid.phase2()
    );

    const fvPatchScalarField& alpha
    (
        patch().lookupPatchField<volScalarField, scalar>
        (
            phased.volScalarField::name()
        )
    );

    const fvPatchVectorField& U
    (
        patch().lookupPatchField<volVectorField, vector>
        (
            IOobject::groupName("U", phased.name())
        )
    );

    const fvPatchScalarField& gs0
    (
        patch().lookupPatchField<volScalarField, scalar>
        (
            IOobject::groupName("gs0", phased.name())
        )
    );

    const fvPatchScalarField& kappa
    (
        patch().lookupPatchField<volScalarField, scalar>
        (
            IOobject::groupName("kappa", phased.name())
        )
    );

    const scalarField& rho = phased.rho().boundaryField()[patch().index()];

    // Near-wall cell value, as stock (explicit in Theta_w: the balance is
    // closed with the value of the adjacent cell of the current iterate)
    const scalarField Theta(patchInternalField());

    const dimensionedScalar alphaMax
    (
        "alphaMax",
        dimless,
        db()
       .lookupObject<IOdictionary>
        (
            IOobject::groupName("turbulenceProperties", phased.name())
        )
       .subDict("RAS")
       .subDict("kineticTheoryCoeffs")
    );

    // Vibration flux Q0 [W/m^2] and the gradient it imposes, Q0/kappa
    const scalar Vrms = rmsWallVelocityAt(db().time().value());

    const scalarField vibrationGrad
    (
        vibrationEnergyFlux(rho, alpha, gs0, Theta, Vrms)
       /max(kappa, kappaSmall)
    );

    // Johnson-Jackson part: expressions identical to stock (same operation
    // order, so that Q0 = 0 reproduces JohnsonJacksonParticleTheta exactly)
    if (restitutionCoefficient_ != 1.0)
    {
        this->refValue() =
            (2.0/3.0)
           *specularityCoefficient_
           *magSqr(U)
           /(scalar(1) - sqr(restitutionCoefficient_));

        // Stock: refGrad = 0. Vibration: refGrad = Q0/kappa (README)
        this->refGrad() = vibrationGrad;

        const scalarField c
        (
             constant::mathematical::pi
            *alpha
            *gs0
            *(scalar(1) - sqr(restitutionCoefficient_))
            *sqrt(3.0*Theta)
            /max(4.0*kappa*alphaMax.value(), SMALL)
        );
        // consistent: c*rho_p, in 1/m (README); stock: c as v1912
        const scalarField cw
        (
            consistentDissipation_ ? scalarField(c*rho) : c
        );

        this->valueFraction() = cw/(cw + patch().deltaCoeffs());
    }
    else
    {
        // e_w = 1: no wall dissipation, the condition degenerates to a fixed
        // gradient (stock); the vibration gradient adds to it.
        this->refValue() = 0.0;

        this->refGrad() =
            pos0(alpha - SMALL)
           *constant::mathematical::pi
           *specularityCoefficient_
           *alpha
           *gs0
           *sqrt(3.0*Theta)
           *magSqr(U)
           /max(6.0*kappa*alphaMax.value(), SMALL)
           *(consistentDissipation_ ? rho : scalarField(rho.size(), 1.0))
          + vibrationGrad;

        this->valueFraction() = 0.0;
    }

    mixedFvPatchScalarField::updateCoeffs();
}


void Foam::pbVibratingWallParticleThetaFvPatchScalarField::write
(
    Ostream& os
) const
{
    // mixed's write adds refValue, refGradient and valueFraction (read by
    // tests; ignored on restart) and the value
    mixedFvPatchScalarField::write(os);
    os.writeEntry("restitutionCoefficient", restitutionCoefficient_);
    os.writeEntry("specularityCoefficient", specularityCoefficient_);
    os.writeEntry("frequency", frequency_);
    os.writeEntry("amplitude", amplitude_);
    if (!schedule_.empty())
    {
        // Always ASCII and without size prefixes: in a binary-format file a
        // sized or fixed-size list would be read back as raw bytes, and a
        // restart must read the schedule (v1912's ITstream has no readRaw).
        const IOstream::streamFormat fmt = os.format(IOstream::ASCII);
        os.writeKeyword("schedule") << token::BEGIN_LIST;
        forAll(schedule_, k)
        {
            const scalarList& w = schedule_[k];
            os  << token::BEGIN_LIST << w[0] << token::SPACE << w[1]
                << token::SPACE << w[2] << token::SPACE << w[3]
                << token::END_LIST;
        }
        os  << token::END_LIST << token::END_STATEMENT << nl;
        os.format(fmt);
    }
    os.writeEntry
    (
        "dissipation",
        word(consistentDissipation_ ? "consistent" : "stock")
    );
}


// ************************************************************************* //
