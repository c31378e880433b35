/*---------------------------------------------------------------------------*\
    powderbench: corrected copy of v1912's JohnsonJacksonParticleSlip
    (differences from stock: openfoam/README.md). GPL v3, derived from
    Copyright (C) 2014-2016 OpenFOAM Foundation.
\*---------------------------------------------------------------------------*/

#include "pbJohnsonJacksonParticleSlipFvPatchVectorField.H"
#include "pbWallCoefficients.H"
#include "addToRunTimeSelectionTable.H"
#include "twoPhaseSystem.H"

namespace Foam
{
    makePatchTypeField
    (
        fvPatchVectorField,
        pbJohnsonJacksonParticleSlipFvPatchVectorField
    );
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::pbJohnsonJacksonParticleSlipFvPatchVectorField::zeroRefValue()
{
    // partialSlip's refValue is the wall velocity of the no-slip part;
    // stock leaves it uninitialised (random wall velocities).
    this->refValue() = Zero;
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::pbJohnsonJacksonParticleSlipFvPatchVectorField::
pbJohnsonJacksonParticleSlipFvPatchVectorField
(
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF
)
:
    partialSlipFvPatchVectorField(p, iF),
    specularityCoefficient_(0),
    wallFrictionAngle_(-1)
{
    zeroRefValue();
}


Foam::pbJohnsonJacksonParticleSlipFvPatchVectorField::
pbJohnsonJacksonParticleSlipFvPatchVectorField
(
    const pbJohnsonJacksonParticleSlipFvPatchVectorField& ptf,
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF,
    const fvPatchFieldMapper& mapper
)
:
    partialSlipFvPatchVectorField(ptf, p, iF, mapper),
    specularityCoefficient_(ptf.specularityCoefficient_),
    wallFrictionAngle_(ptf.wallFrictionAngle_)
{
    // Mapped faces would carry ptf's (zero) refValue, but faces the mapper
    // creates are not guaranteed to be initialised: zero all of them.
    zeroRefValue();
}


Foam::pbJohnsonJacksonParticleSlipFvPatchVectorField::
pbJohnsonJacksonParticleSlipFvPatchVectorField
(
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF,
    const dictionary& dict
)
:
    partialSlipFvPatchVectorField(p, iF),
    specularityCoefficient_
    (
        readWallCoefficient
        (
            dict, "specularityCoefficient", p, iF.name(),
            0, false, 1        // (0, 1]
        )
    ),
    wallFrictionAngle_
    (
        dict.found("wallFrictionAngle", keyType::LITERAL)
      ? readWallCoefficient
        (
            dict, "wallFrictionAngle", p, iF.name(), 0, true, 89.999
        )
      : -1
    )
{
    zeroRefValue();

    fvPatchVectorField::operator=
    (
        vectorField("value", dict, p.size())
    );
}


Foam::pbJohnsonJacksonParticleSlipFvPatchVectorField::
pbJohnsonJacksonParticleSlipFvPatchVectorField
(
    const pbJohnsonJacksonParticleSlipFvPatchVectorField& ptf
)
:
    partialSlipFvPatchVectorField(ptf),
    specularityCoefficient_(ptf.specularityCoefficient_),
    wallFrictionAngle_(ptf.wallFrictionAngle_)
{
    zeroRefValue();
}


Foam::pbJohnsonJacksonParticleSlipFvPatchVectorField::
pbJohnsonJacksonParticleSlipFvPatchVectorField
(
    const pbJohnsonJacksonParticleSlipFvPatchVectorField& ptf,
    const DimensionedField<vector, volMesh>& iF
)
:
    partialSlipFvPatchVectorField(ptf, iF),
    specularityCoefficient_(ptf.specularityCoefficient_),
    wallFrictionAngle_(ptf.wallFrictionAngle_)
{
    zeroRefValue();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::pbJohnsonJacksonParticleSlipFvPatchVectorField::autoMap
(
    const fvPatchFieldMapper& m
)
{
    partialSlipFvPatchVectorField::autoMap(m);
    zeroRefValue();
}


void Foam::pbJohnsonJacksonParticleSlipFvPatchVectorField::rmap
(
    const fvPatchVectorField& ptf,
    const labelList& addr
)
{
    partialSlipFvPatchVectorField::rmap(ptf, addr);
    zeroRefValue();
}


void Foam::pbJohnsonJacksonParticleSlipFvPatchVectorField::updateCoeffs()
{
    if (updated())
    {
        return;
    }

    // Unchanged from stock from here on.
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

    const fvPatchScalarField& gs0
    (
        patch().lookupPatchField<volScalarField, scalar>
        (
            IOobject::groupName("gs0", phased.name())
        )
    );

    const scalarField nu
    (
        patch().lookupPatchField<volScalarField, scalar>
        (
            IOobject::groupName("nut", phased.name())
        )
    );

    const scalarField nuFric
    (
        patch().lookupPatchField<volScalarField, scalar>
        (
            IOobject::groupName("nuFric", phased.name())
        )
    );

    const word ThetaName(IOobject::groupName("Theta", phased.name()));

    const fvPatchScalarField& Theta
    (
        db().foundObject<volScalarField>(ThetaName)
      ? patch().lookupPatchField<volScalarField, scalar>(ThetaName)
      : alpha
    );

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

    // Johnson & Jackson (1987) slip: (nut - nuFric) is the collisional
    // viscosity; SMALL only guards the division where it vanishes.
    const scalarField c
    (
        constant::mathematical::pi
       *alpha
       *gs0
       *specularityCoefficient_
       *sqrt(3.0*Theta)
       /max(6.0*(nu - nuFric)*alphaMax.value(), SMALL)
    );

    if (wallFrictionAngle_ < 0)
    {
        this->valueFraction() = c/(c + patch().deltaCoeffs());
        partialSlipFvPatchVectorField::updateCoeffs();
        return;
    }

    // Johnson & Jackson (1987) with the Coulomb part: the total particle
    // stress at the wall (nut, frictional included) balances the collisional
    // resistance k |u_w| and N_f tan(delta). With the face gradient
    // (u_P - u_w) deltaCoeffs this gives the slip speed in closed form,
    //     |u_w| = max(nut Delta |u_P| - N tan(delta), 0)/(nut Delta + k),
    // (u_w = 0: the wall holds the powder, static friction) and the
    // valueFraction 1 - |u_w|/|u_P| of partialSlip. Kinematic: N = p_f/rho.
    const scalarField k
    (
        constant::mathematical::pi*alpha*gs0*specularityCoefficient_
       *sqrt(3.0*Theta)/(6.0*alphaMax.value())
    );
    const scalarField N
    (
        wallFrictionalPressure(phased, alphaMax)/phased.rho().boundaryField()[patch().index()]
    );
    const scalar tanDelta =
        tan(wallFrictionAngle_*constant::mathematical::pi/180.0);
    const scalarField nuDelta(max(nu, SMALL)*patch().deltaCoeffs());
    const scalarField uP
    (
        mag(transform(I - sqr(patch().nf()), this->patchInternalField()))
    );
    const scalarField uWall
    (
        max(nuDelta*uP - N*tanDelta, scalar(0))/(nuDelta + k)
    );
    // uP = 0: nothing to slip, the wall value is 0 either way
    this->valueFraction() = 1.0 - uWall/max(uP, VSMALL);

    partialSlipFvPatchVectorField::updateCoeffs();
}


Foam::tmp<Foam::scalarField>
Foam::pbJohnsonJacksonParticleSlipFvPatchVectorField::wallFrictionalPressure
(
    const phaseModel& phase,
    const dimensionedScalar& alphaMax
) const
{
    const dictionary& coeffs =
        db()
       .lookupObject<IOdictionary>
        (
            IOobject::groupName("turbulenceProperties", phase.name())
        )
       .subDict("RAS")
       .subDict("kineticTheoryCoeffs");

    if (!frictionModel_.valid())
    {
        frictionModel_ =
            kineticTheoryModels::frictionalStressModel::New(coeffs);
    }
    const dimensionedScalar alphaMinFriction
    (
        "alphaMinFriction", dimless, coeffs
    );
    const volScalarField pf
    (
        frictionModel_->frictionalPressure(phase, alphaMinFriction, alphaMax)
    );
    return tmp<scalarField>::New(pf.boundaryField()[patch().index()]);
}


void Foam::pbJohnsonJacksonParticleSlipFvPatchVectorField::write
(
    Ostream& os
) const
{
    fvPatchVectorField::write(os);
    os.writeEntry("specularityCoefficient", specularityCoefficient_);
    if (wallFrictionAngle_ >= 0)
    {
        os.writeEntry("wallFrictionAngle", wallFrictionAngle_);
    }
    writeEntry("value", os);
}


// ************************************************************************* //
