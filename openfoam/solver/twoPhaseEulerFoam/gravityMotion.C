/*---------------------------------------------------------------------------*\
powderbench overlay file (NOT in stock OpenFOAM v1912): time-varying gravity
(paper Eq 31, Eq 34-37) and the centrifugal source of Eq 38 for
twoPhaseEulerFoam.  See gravityMotion.H for the dictionary.
\*---------------------------------------------------------------------------*/

#include "gravityMotion.H"
#include "gravityMeshObject.H"
#include "Switch.H"

// * * * * * * * * * * * * * * * Private Functions * * * * * * * * * * * * * //

Foam::vector Foam::gravityMotion::unitVector
(
    const dictionary& dict,
    const word& keyword,
    const vector& deflt
)
{
    const vector v(dict.getOrDefault<vector>(keyword, deflt));
    if (mag(v) < SMALL)
    {
        FatalIOErrorInFunction(dict)
            << "gravityMotion: " << keyword << " = " << v
            << " has no direction (zero length)" << exit(FatalIOError);
    }
    return v/mag(v);
}


void Foam::gravityMotion::coneBasis
(
    const dictionary& dict,
    const vector& n,
    vector& e1,
    vector& e2
)
{
    // Default reference (0 0 1) reproduces Eq 35-37 for axis (0 1 0):
    // e1 = z, e2 = y x z = x.
    const vector defaultRef
    (
        mag(n ^ vector(0, 0, 1)) > 1e-6
      ? vector(0, 0, 1)
      : vector(1, 0, 0)
    );
    const vector ref(dict.getOrDefault<vector>("referenceDirection", defaultRef));
    e1 = ref - (ref & n)*n;
    if (mag(e1) < 1e-6*max(mag(ref), SMALL))
    {
        FatalIOErrorInFunction(dict)
            << "gravityMotion: referenceDirection = " << ref
            << " is parallel to the cone axis " << n << exit(FatalIOError);
    }
    e1 /= mag(e1);
    e2 = n ^ e1;
}


void Foam::gravityMotion::readCentrifugal(const dictionary& dict)
{
    particlePhase_ = dict.get<word>("particlePhase");
    if
    (
        particlePhase_ != fluid_.phase1().name()
     && particlePhase_ != fluid_.phase2().name()
    )
    {
        FatalIOErrorInFunction(dict)
            << "gravityMotion: particlePhase = "
            << particlePhase_ << " is neither "
            << fluid_.phase1().name() << " nor "
            << fluid_.phase2().name() << exit(FatalIOError);
    }
    origin_ = dict.get<point>("origin");

    if (dict.getOrDefault<Switch>("writeCentrifugalSource", false))
    {
        centrifugalSourcePtr_.reset
        (
            new volVectorField
            (
                IOobject
                (
                    IOobject::groupName("centrifugalSource", particlePhase_),
                    mesh_.time().timeName(),
                    mesh_,
                    IOobject::NO_READ,
                    IOobject::AUTO_WRITE
                ),
                mesh_,
                dimensionedVector(dimDensity*dimAcceleration, Zero)
            )
        );
    }
}


const Foam::gravityMotion::programStep&
Foam::gravityMotion::stepAt(const scalar t) const
{
    // A step owns [start, end); a time within a rounding of a boundary (the
    // solver lands on it with adjustableRunTime) belongs to the next step.
    const scalar tol = 1e-9*max(steps_.last().end, 1.0);
    forAll(steps_, k)
    {
        if (t < steps_[k].end - tol)
        {
            return steps_[k];
        }
    }
    return steps_.last();
}


void Foam::gravityMotion::readProgram(const dictionary& dict)
{
    type_ = motionType::program;
    if (mag(g0_) < SMALL)
    {
        FatalIOErrorInFunction(dict)
            << "gravityMotion program: constant/g = " << g0_
            << " is zero; the program sets only g's direction"
            << exit(FatalIOError);
    }
    const List<dictionary> stepDicts(dict.lookup("steps"));
    if (stepDicts.empty())
    {
        FatalIOErrorInFunction(dict)
            << "gravityMotion program: steps is empty; give one step or more"
            << exit(FatalIOError);
    }
    steps_.setSize(stepDicts.size());
    scalar start = 0;
    bool rotates = false;
    forAll(stepDicts, k)
    {
        const dictionary& sd = stepDicts[k];
        const scalar duration = sd.get<scalar>("duration");
        const scalar halfAngleDeg = sd.getOrDefault<scalar>("halfAngle", 0);
        const scalar omega = sd.getOrDefault<scalar>("omega", 0);
        // Written so that NaN is refused too
        if (!(duration > 0) || !(halfAngleDeg >= 0 && halfAngleDeg < 90) || !(omega >= 0))
        {
            FatalIOErrorInFunction(dict)
                << "gravityMotion program: step " << k << " has duration "
                << duration << " s (allowed > 0), halfAngle " << halfAngleDeg
                << " deg (allowed [0, 90)), omega " << omega
                << " rad/s (allowed >= 0)" << exit(FatalIOError);
        }
        programStep& s = steps_[k];
        s.start = start;
        s.end = start + duration;
        s.axis = -unitVector(sd, "direction", vector(0, -1, 0));
        coneBasis(sd, s.axis, s.e1, s.e2);
        s.halfAngle = degToRad(halfAngleDeg);
        s.omega = omega;
        rotates = rotates || omega > 0;
        start = s.end;

        Info<< "gravityMotion: program step " << k << " [" << s.start << ", "
            << s.end << ") s, direction " << -s.axis << ", halfAngle "
            << halfAngleDeg << " deg, omega " << omega << " rad/s" << endl;
    }

    centrifugal_ = rotates && dict.getOrDefault<Switch>("centrifugal", true);
    if (centrifugal_)
    {
        readCentrifugal(dict);
    }
    Info<< "gravityMotion: program of " << steps_.size() << " steps, "
        << start << " s, |g| " << mag(g0_) << ", centrifugal "
        << Switch(centrifugal_) << endl;
}


void Foam::gravityMotion::read(const dictionary& dict)
{
    const word typeName(dict.get<word>("type"));

    if (typeName == "sinusoidal")
    {
        type_ = motionType::sinusoidal;
        frequency_ = dict.get<scalar>("frequency");
        amplitude_ = dict.get<scalar>("amplitude");
        if (frequency_ < 0 || amplitude_ < 0)
        {
            FatalIOErrorInFunction(dict)
                << "gravityMotion sinusoidal: frequency = " << frequency_
                << " Hz and amplitude = " << amplitude_
                << " m must both be >= 0" << exit(FatalIOError);
        }
        if (mag(g0_) < SMALL)
        {
            // The vibration acts along g0: no direction without g0.
            FatalIOErrorInFunction(dict)
                << "gravityMotion sinusoidal: constant/g = " << g0_
                << " is zero; the vibration direction is that of g"
                << exit(FatalIOError);
        }
        Info<< "gravityMotion: sinusoidal, frequency " << frequency_
            << " Hz, amplitude " << amplitude_ << " m, Gamma = a w^2/|g| = "
            << amplitude_*sqr(constant::mathematical::twoPi*frequency_)
              /mag(g0_)
            << endl;
    }
    else if (typeName == "precessing")
    {
        type_ = motionType::precessing;

        const scalar halfAngleDeg = dict.get<scalar>("halfAngle");
        // theta >= 90 deg would turn gravity "up" the axis; the paper uses
        // 0-20 deg.  Written so that NaN is refused too.
        if (!(halfAngleDeg >= 0 && halfAngleDeg < 90))
        {
            FatalIOErrorInFunction(dict)
                << "gravityMotion precessing: halfAngle = " << halfAngleDeg
                << " deg is outside [0, 90)" << exit(FatalIOError);
        }
        halfAngle_ = degToRad(halfAngleDeg);

        omega_ = dict.get<scalar>("omega");
        if (!(omega_ >= 0))
        {
            // Project rule: negative coefficients are refused; reverse the
            // sense of precession with referenceDirection/axis instead.
            FatalIOErrorInFunction(dict)
                << "gravityMotion precessing: omega = " << omega_
                << " rad/s must be >= 0" << exit(FatalIOError);
        }

        axis_ = unitVector(dict, "axis", vector(0, 1, 0));
        coneBasis(dict, axis_, e1_, e2_);

        if (mag(g0_) > SMALL && ((g0_/mag(g0_)) & axis_) > -1 + 1e-6)
        {
            WarningInFunction
                << "constant/g = " << g0_ << " is not along -axis = "
                << -axis_ << "; precessing uses only |g| = " << mag(g0_)
                << nl << endl;
        }

        centrifugal_ = dict.getOrDefault<Switch>("centrifugal", true);
        if (centrifugal_)
        {
            readCentrifugal(dict);
            rotationAxis_ = unitVector(dict, "rotationAxis", axis_);
        }

        Info<< "gravityMotion: precessing, halfAngle " << halfAngleDeg
            << " deg, omega " << omega_ << " rad/s, axis " << axis_
            << ", e1 " << e1_ << ", e2 " << e2_ << ", |g| " << mag(g0_)
            << ", centrifugal " << Switch(centrifugal_);
        if (centrifugal_)
        {
            Info<< " on " << particlePhase_ << ", rotationAxis "
                << rotationAxis_ << ", origin " << origin_;
        }
        Info<< endl;
    }
    else if (typeName == "program")
    {
        readProgram(dict);
    }
    else
    {
        FatalIOErrorInFunction(dict)
            << "gravityMotion: type = " << typeName
            << " is unknown; valid: sinusoidal precessing program"
            << exit(FatalIOError);
    }
}


// * * * * * * * * * * * * * * * * Constructor  * * * * * * * * * * * * * * //

Foam::gravityMotion::gravityMotion
(
    const fvMesh& mesh,
    const twoPhaseSystem& fluid,
    const uniformDimensionedScalarField& hRef,
    volScalarField& gh,
    surfaceScalarField& ghf,
    const volScalarField& p,
    volScalarField& p_rgh
)
:
    mesh_(mesh),
    fluid_(fluid),
    hRef_(hRef),
    gh_(gh),
    ghf_(ghf),
    p_(p),
    p_rgh_(p_rgh),
    // Changed in place on purpose: readGravitationalAcceleration.H hands
    // out a const reference, but twoPhaseSystem/phasePair keep a reference
    // to this object and prghPressure-type BCs look it up each evaluation,
    // so one in-place update keeps them all consistent.
    g_(const_cast<meshObjects::gravity&>(meshObjects::gravity::New(mesh.time()))),
    g0_(g_.value()),
    type_(motionType::none),
    frequency_(0),
    amplitude_(0),
    halfAngle_(0),
    omega_(0),
    axis_(0, 1, 0),
    e1_(0, 0, 1),
    e2_(1, 0, 0),
    centrifugal_(false),
    particlePhase_(),
    rotationAxis_(0, 1, 0),
    origin_(Zero)
{
    IOobject io
    (
        "gravityMotion",
        mesh.time().constant(),
        mesh,
        IOobject::MUST_READ,
        IOobject::NO_WRITE,
        false
    );

    if (io.typeHeaderOk<IOdictionary>(true))
    {
        read(IOdictionary(io));
        update();   // g, gh, ghf, p_rgh of the start time
    }
    else
    {
        Info<< "gravityMotion: no constant/gravityMotion, constant g (stock)"
            << endl;
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::vector Foam::gravityMotion::gAt(const scalar t) const
{
    switch (type_)
    {
        case motionType::sinusoidal:
        {
            // Paper Eq 31 prints a = g (1 - a w^2 sin(w t)): a w^2 is an
            // acceleration, so that is dimensionally inconsistent.  The
            // consistent form, used here, divides by |g|:
            //   g_eff = g (1 - Gamma sin(w t)),  Gamma = a w^2/|g|,
            // i.e. g - a_floor with floor displacement a sin(w t) along -g
            // (floor acceleration -a w^2 sin(w t) along -g).  Gamma is the
            // usual dimensionless vibration acceleration of vibrated beds.
            const scalar w = constant::mathematical::twoPi*frequency_;
            const scalar Gamma = amplitude_*sqr(w)/mag(g0_);
            return g0_*(1 - Gamma*sin(w*t));
        }
        case motionType::precessing:
        {
            // Eq 34-37 generalised to a cone axis n (Eq 35-37 for n = y).
            return mag(g0_)
               *(
                   -cos(halfAngle_)*axis_
                  + sin(halfAngle_)*(cos(omega_*t)*e1_ + sin(omega_*t)*e2_)
                );
        }
        case motionType::program:
        {
            const programStep& s = stepAt(t);
            const scalar phase = s.omega*(t - s.start);
            return mag(g0_)
               *(
                   -cos(s.halfAngle)*s.axis
                  + sin(s.halfAngle)*(cos(phase)*s.e1 + sin(phase)*s.e2)
                );
        }
        default:
            return g0_;
    }
}


void Foam::gravityMotion::update()
{
    if (!active())
    {
        return;
    }

    const scalar t = mesh_.time().value();
    g_.value() = gAt(t);

    // Same ghRef and gh, ghf as the stock gh.H, with the new g.
    const dimensionedVector& g = g_;
    const dimensionedScalar ghRef
    (
        mag(g.value()) > SMALL
      ? g & (cmptMag(g.value())/mag(g.value()))*hRef_
      : dimensionedScalar("ghRef", g.dimensions()*dimLength, 0)
    );
    gh_ = (g & mesh_.C()) - ghRef;
    ghf_ = (g & mesh_.Cf()) - ghRef;

    // p is the primary pressure: keep it continuous, shift p_rgh.
    p_rgh_ = p_ - fluid_.rho()*gh_;

    OSstream& os = Info();
    const int oldPrecision = os.precision(15);
    os  << "gravityMotion: t = " << t << " g = " << g.value() << nl;
    os.precision(oldPrecision);
}


Foam::tmp<Foam::volVectorField>
Foam::gravityMotion::centrifugalAcceleration() const
{
    vector W0(omega_*rotationAxis_);
    if (type_ == motionType::program)
    {
        const programStep& s = stepAt(mesh_.time().value());
        W0 = s.omega*s.axis;
    }
    const dimensionedVector W("W", dimless/dimTime, W0);
    const dimensionedVector r0("origin", dimLength, origin_);

    // Eq 38 without rho: -(W x (W x r)), r measured from the origin.
    return -(W ^ (W ^ (mesh_.C() - r0)));
}


void Foam::gravityMotion::addCentrifugalSource
(
    const phaseModel& phase,
    fvVectorMatrix& eqn
)
{
    if
    (
        (type_ != motionType::precessing && type_ != motionType::program)
     || !centrifugal_
     || phase.name() != particlePhase_
    )
    {
        return;
    }

    // Explicit body force per unit volume alpha rho a_cf; the air phase is
    // left out as in the paper (its density is ~1e-3 of the particles').
    const volVectorField source
    (
        IOobject::groupName("centrifugalSource", phase.name()),
        phase*phase.rho()*centrifugalAcceleration()
    );

    eqn -= source;

    if (centrifugalSourcePtr_.valid())
    {
        centrifugalSourcePtr_() = source;
    }
}


// ************************************************************************* //
