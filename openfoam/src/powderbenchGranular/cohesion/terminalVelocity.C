/*---------------------------------------------------------------------------*\
    powderbench: terminal settling velocity (see the header).
\*---------------------------------------------------------------------------*/

#include "terminalVelocity.H"

namespace
{
    // Eq 14: C_d = 0.44 for Re >= ReNewton
    const Foam::scalar ReNewton = 1000;
    const Foam::scalar CdNewton = 0.44;
    // Newton iteration: relative step at which Re is converged (machine
    // precision level) and a cap that is never reached in practice
    const Foam::scalar ReRelTol = 1e-14;
    const int maxNewtonIter = 100;
}


Foam::scalar Foam::powderbench::terminalVelocity
(
    const scalar d,
    const scalar rhoS,
    const scalar rhoG,
    const scalar muG,
    const scalar g
)
{
    if (!(d > 0 && muG > 0 && g > 0 && rhoG > 0 && rhoS > rhoG))
    {
        FatalErrorInFunction
            << "terminal velocity (paper Eq 27) undefined for d = " << d
            << " m, rho_s = " << rhoS << ", rho_g = " << rhoG
            << " kg/m3, mu_g = " << muG << " Pa s, |g| = " << g
            << " m/s2: needs d, mu_g, |g| > 0 and rho_s > rho_g > 0"
            << exit(FatalError);
    }

    // C_d Re^2 at the terminal state, (4/3) Ar
    const scalar CdRe2 = (4.0/3.0)*rhoG*(rhoS - rhoG)*g*pow3(d)/sqr(muG);

    scalar Re = 0;

    if (CdRe2 >= CdNewton*sqr(ReNewton))
    {
        Re = sqrt(CdRe2/CdNewton);
    }
    else
    {
        Re = CdRe2/24.0;  // Stokes: above the root (openfoam/README.md)

        for (int iter = 0; iter < maxNewtonIter; ++iter)
        {
            const scalar F = 24.0*Re + 3.6*pow(Re, 1.687) - CdRe2;
            const scalar dFdRe = 24.0 + 3.6*1.687*pow(Re, 0.687);
            const scalar step = F/dFdRe;

            Re -= step;

            if (mag(step) <= ReRelTol*Re)
            {
                break;
            }
        }
    }

    return Re*muG/(rhoG*d);
}


Foam::tmp<Foam::volScalarField> Foam::powderbench::terminalVelocity
(
    const volScalarField& d,
    const volScalarField& rhoS,
    const volScalarField& rhoG,
    const volScalarField& muG,
    const scalar g
)
{
    tmp<volScalarField> tuT
    (
        new volScalarField
        (
            IOobject
            (
                "terminalVelocity",
                d.mesh().time().timeName(),
                d.mesh(),
                IOobject::NO_READ,
                IOobject::NO_WRITE,
                false
            ),
            d.mesh(),
            dimensionedScalar(dimVelocity, Zero)
        )
    );

    volScalarField& uT = tuT.ref();

    forAll(uT, celli)
    {
        uT[celli] = terminalVelocity
        (
            d[celli], rhoS[celli], rhoG[celli], muG[celli], g
        );
    }

    volScalarField::Boundary& uTBf = uT.boundaryFieldRef();

    forAll(uTBf, patchi)
    {
        scalarField& uTp = uTBf[patchi];

        forAll(uTp, facei)
        {
            uTp[facei] = terminalVelocity
            (
                d.boundaryField()[patchi][facei],
                rhoS.boundaryField()[patchi][facei],
                rhoG.boundaryField()[patchi][facei],
                muG.boundaryField()[patchi][facei],
                g
            );
        }
    }

    return tuT;
}
